#include "widgets/plot/plot_overlay.h"

#include <algorithm>

#include <QChartView>
#include <QGraphicsLineItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QPen>

#include "widgets/plot/plot_palette.h"

namespace sma::ui {

namespace {
QGraphicsLineItem* makeLine(QGraphicsScene* s, const QPen& pen) {
    auto* l = s->addLine(QLineF(), pen);
    l->setZValue(50);
    l->setVisible(false);
    return l;
}
} // namespace

PlotOverlay::PlotOverlay(QChartView* view) : view_(view), readout_(new QLabel(view)) {
    QGraphicsScene* s = view_->scene();
    cursorLines_[0] = makeLine(s, QPen(seriesColor(colors::vermillion, false), 1.2, Qt::SolidLine));
    cursorLines_[1] = makeLine(s, QPen(seriesColor(colors::blue, false), 1.2, Qt::SolidLine));
    hoverLine_ = makeLine(s, QPen(QColor(128, 128, 128), 1.0, Qt::DotLine));
    readout_->setAttribute(Qt::WA_TransparentForMouseEvents);
    readout_->setTextFormat(Qt::RichText);
    readout_->setVisible(false);
    setDark(false);
}

void PlotOverlay::setDark(bool dark) {
    dark_ = dark;
    readout_->setStyleSheet(dark ? QStringLiteral("QLabel{background:rgba(20,20,20,200);color:#e0e0e0;"
                                                  "border:1px solid #555;padding:2px;font-size:9pt}")
                                 : QStringLiteral("QLabel{background:rgba(255,255,255,215);color:#202020;"
                                                  "border:1px solid #bbb;padding:2px;font-size:9pt}"));
    for (auto* t : markerLabels_) t->setBrush(textColor(dark));
}

void PlotOverlay::layout(const QRectF& plotScene, double t0, double t1) {
    area_ = plotScene;
    t0_ = t0;
    t1_ = t1;
    place();
}

void PlotOverlay::setCursor(int which, double t_s) {
    cursors_[std::size_t(which & 1)] = t_s;
    place();
}

void PlotOverlay::setHover(double t_s) {
    hover_ = t_s;
    place();
}

void PlotOverlay::setMarkers(const std::vector<EventMarker>& events) {
    markers_ = events;
    std::fill(shown_.begin(), shown_.end(), std::size_t(-1)); // indices into the old list
    place();
}

std::size_t PlotOverlay::markersShown() const {
    std::size_t n = 0;
    for (auto* l : markerLines_) n += l->isVisible() ? 1 : 0;
    return n;
}

void PlotOverlay::showMarker(std::size_t item, std::size_t marker) {
    if (item == markerLines_.size()) {
        QGraphicsScene* s = view_->scene();
        markerLines_.push_back(makeLine(s, QPen(seriesColor(colors::purple, false), 1.0, Qt::DashLine)));
        auto* label = s->addSimpleText(QString());
        label->setZValue(51);
        label->setBrush(textColor(dark_));
        QFont f = label->font();
        f.setPointSizeF(f.pointSizeF() * 0.8);
        label->setFont(f);
        markerLabels_.push_back(label);
        shown_.push_back(std::size_t(-1));
    }
    if (shown_[item] == marker) return; // text set already (a frame costs no text layout)
    shown_[item] = marker;
    const QString& text = markers_[marker].text;
    markerLabels_[item]->setText(text.size() > 24 ? text.left(22) + QStringLiteral("…") : text);
    markerLabels_[item]->setToolTip(QStringLiteral("t = %1 s: %2").arg(markers_[marker].t_s, 0, 'f', 3).arg(text));
    markerLines_[item]->setToolTip(markerLabels_[item]->toolTip());
}

void PlotOverlay::setReadout(const QString& html) {
    readout_->setText(html);
    readout_->setVisible(!html.isEmpty());
    readout_->adjustSize();
    place();
}

void PlotOverlay::place() {
    auto vline = [&](QGraphicsLineItem* l, double t) {
        const bool on = visible(t) && area_.width() > 0;
        l->setVisible(on);
        if (on) l->setLine(QLineF(xOf(t), area_.top(), xOf(t), area_.bottom()));
    };
    vline(cursorLines_[0], cursors_[0]);
    vline(cursorLines_[1], cursors_[1]);
    vline(hoverLine_, hover_);
    // The markers in view, newest first, each on a pooled item.
    std::size_t item = 0;
    if (area_.width() > 0)
        for (std::size_t j = markers_.size(); j-- > 0 && item < kMaxMarkers;) {
            const double t = markers_[j].t_s;
            if (!visible(t)) continue;
            showMarker(item, j);
            vline(markerLines_[item], t);
            markerLabels_[item]->setVisible(true);
            markerLabels_[item]->setPos(xOf(t) + 2, area_.top() + 2 + 11.0 * double(j % 3));
            ++item;
        }
    for (; item < markerLines_.size(); ++item) {
        markerLines_[item]->setVisible(false);
        markerLabels_[item]->setVisible(false);
    }
    if (readout_->isVisible()) {
        const QPoint topLeft = view_->mapFromScene(area_.topLeft());
        readout_->move(topLeft.x() + 6, topLeft.y() + 4);
        readout_->raise();
    }
}

} // namespace sma::ui
