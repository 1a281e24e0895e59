#include "widgets/plot/xy_plot.h"

#include <QLegendMarker>
#include <QLineSeries>
#include <QScatterSeries>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

#include "widgets/plot/chart_export.h"
#include "widgets/plot/chart_style.h"

namespace sma::ui {

XyPlot::XyPlot(const QString& title, const QString& xTitle, const QString& yTitle, QWidget* parent)
    : QChartView(new QChart, parent), title_(title), x_(new QValueAxis), y_(new QValueAxis) {
    prepareChartView(this);
    chart()->setTitle(title);
    x_->setTitleText(xTitle);
    y_->setTitleText(yTitle);
    chart()->addAxis(x_, Qt::AlignBottom);
    chart()->addAxis(y_, Qt::AlignLeft);
    setAppearance(look_);
}

void XyPlot::addSeries(const XySeriesSpec& s) {
    QXYSeries* points = nullptr;
    if (s.style == XyStyle::Points) {
        auto* dots = new QScatterSeries;
        dots->setMarkerSize(3.5);
        dots->setMarkerShape(QScatterSeries::MarkerShapeCircle);
        points = dots;
    } else {
        points = new QLineSeries;
    }
    Entry e{s, points, new QScatterSeries};
    e.line->setName(s.name);
    e.line->setUseOpenGL(false);
    e.now->setUseOpenGL(false);
    e.now->setMarkerSize(9);
    for (QAbstractSeries* a : std::initializer_list<QAbstractSeries*>{e.line, e.now}) {
        chart()->addSeries(a);
        a->attachAxis(x_);
        a->attachAxis(y_);
    }
    for (QLegendMarker* m : chart()->legend()->markers(e.now)) m->setVisible(false);
    series_.push_back(e);
    setAppearance(look_);
}

void XyPlot::clearSeries() {
    for (Entry& e : series_) {
        chart()->removeSeries(e.line);
        chart()->removeSeries(e.now);
        delete e.line;
        delete e.now;
    }
    series_.clear();
    lastVersions_.clear();
    dirty_ = true;
}

void XyPlot::setAxisTitles(const QString& xTitle, const QString& yTitle) {
    x_->setTitleText(xTitle);
    y_->setTitleText(yTitle);
}

void XyPlot::setWindow(double seconds) {
    window_s_ = seconds > 0 && std::isfinite(seconds) ? seconds : 0.0;
    dirty_ = true;
}

void XyPlot::setTimeRange(double t0, double t1) {
    live_ = false;
    r0_ = std::min(t0, t1);
    r1_ = std::max(t0, t1);
    dirty_ = true;
    refresh();
}

void XyPlot::followLive() {
    live_ = true;
    dirty_ = true;
}

void XyPlot::setAppearance(const PlotAppearance& a) {
    look_ = a;
    styleChart(chart(), a);
    applyRenderHints(this, a);
    for (const Entry& e : series_) {
        const QColor c = seriesColor(e.spec.color, a.dark);
        QPen pen(c, a.lineWidth);
        pen.setCosmetic(true);
        if (auto* dots = qobject_cast<QScatterSeries*>(e.line)) {
            // Translucent dots: where the loop is dense it reads darker, as a band would.
            QColor fill = c;
            fill.setAlphaF(0.55);
            dots->setColor(fill);
            dots->setBorderColor(Qt::transparent);
        } else {
            e.line->setPen(pen);
        }
        e.now->setColor(c);
        e.now->setBorderColor(a.dark ? Qt::white : Qt::black);
    }
    dirty_ = true;
}

void XyPlot::refresh() {
    if (!isVisible() && !dirty_) return; // a hidden tab draws when it is shown
    std::vector<std::uint64_t> versions;
    for (const Entry& e : series_) versions.push_back(e.spec.table ? e.spec.table->version() : 0);
    if (!dirty_ && versions == lastVersions_) return;
    dirty_ = false;
    lastVersions_ = versions;
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    points_ = 0;
    for (Entry& e : series_) {
        const SampleTable* t = e.spec.table;
        QList<QPointF> pts;
        if (t && !t->empty()) {
            const double tEnd = live_ ? t->lastTime() : r1_;
            const double tStart = live_ ? (window_s_ > 0 ? tEnd - window_s_ : t->firstTime()) : r0_;
            const std::size_t i0 = t->lowerBound(tStart), i1 = t->lowerBound(std::nextafter(tEnd, INFINITY));
            const std::size_t stride = std::max<std::size_t>(1, (i1 - i0) / kMaxPoints);
            pts.reserve(qsizetype((i1 - i0) / stride + 2));
            auto add = [&](std::size_t i) {
                const float x = t->value(i, e.spec.xColumn), y = t->value(i, e.spec.yColumn);
                if (!std::isfinite(x) || !std::isfinite(y)) return;
                pts.append(QPointF(x, y));
                xlo = std::min(xlo, double(x));
                xhi = std::max(xhi, double(x));
                ylo = std::min(ylo, double(y));
                yhi = std::max(yhi, double(y));
            };
            for (std::size_t i = i0; i < i1; i += stride) add(i);
            if (i1 > i0 && (i1 - 1 - i0) % stride != 0) add(i1 - 1);
        }
        points_ += pts.size();
        if (!pts.isEmpty()) e.now->replace({pts.back()});
        else e.now->clear();
        e.line->replace(pts);
    }
    auto pad = [](double lo, double hi, QValueAxis* ax) {
        if (!(hi >= lo)) return;
        double s = hi - lo;
        if (!(s > 0)) s = std::max(std::abs(lo) * 0.1, 1e-3);
        setNiceRange(ax, lo - 0.05 * s, hi + 0.05 * s, 5);
    };
    pad(xlo, xhi, x_);
    pad(ylo, yhi, y_);
}

QString XyPlot::exportTo(const QString& path) {
    dirty_ = true;
    refresh();
    return exportWidget(this, path, title_);
}

} // namespace sma::ui
