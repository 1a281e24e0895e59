#include "widgets/plot/time_series_plot.h"

#include <QAreaSeries>
#include <QContextMenuEvent>
#include <QFileDialog>
#include <QJsonArray>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMenu>
#include <QMouseEvent>
#include <QValueAxis>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <limits>

#include "widgets/plot/chart_export.h"
#include "widgets/plot/chart_style.h"
#include "widgets/plot/min_max_decimator.h"
#include "widgets/plot/plot_overlay.h"

namespace sma::ui {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void extend(const QList<QPointF>& pts, double& lo, double& hi) {
    for (const QPointF& p : pts) {
        if (std::isnan(p.y())) continue; // a gap in the line
        if (std::isnan(lo) || p.y() < lo) lo = p.y();
        if (std::isnan(hi) || p.y() > hi) hi = p.y();
    }
}

QString fmtValue(double v) {
    if (!std::isfinite(v)) return QStringLiteral("–");
    const double a = std::abs(v);
    if (a != 0 && (a < 1e-3 || a >= 1e5)) return QString::number(v, 'e', 3);
    return QString::number(v, 'f', a < 1 ? 4 : a < 100 ? 3 : 1);
}
} // namespace

TimeSeriesPlot::TimeSeriesPlot(const QString& title, const QString& leftAxisTitle, const QString& rightAxisTitle,
                               QWidget* parent)
    : QChartView(new QChart, parent), title_(title), x_(new QValueAxis), yLeft_(new QValueAxis) {
    prepareChartView(this);
    QChart* c = chart();
    c->setTitle(title);
    x_->setTitleText(QStringLiteral("t (s)"));
    yLeft_->setTitleText(leftAxisTitle);
    c->addAxis(x_, Qt::AlignBottom);
    c->addAxis(yLeft_, Qt::AlignLeft);
    if (!rightAxisTitle.isEmpty()) {
        yRight_ = new QValueAxis;
        yRight_->setTitleText(rightAxisTitle);
        c->addAxis(yRight_, Qt::AlignRight);
    }
    overlay_ = new PlotOverlay(this);
    setMouseTracking(true);
    setAppearance(look_);
}

TimeSeriesPlot::~TimeSeriesPlot() { delete overlay_; }

void TimeSeriesPlot::addSeries(const SeriesSpec& s) {
    Line l{s, new QLineSeries};
    l.series->setName(s.name);
    l.series->setUseOpenGL(false);
    chart()->addSeries(l.series);
    l.series->attachAxis(x_);
    l.series->attachAxis(yAxis(s.side) ? yAxis(s.side) : yLeft_);
    QLineSeries* ser = l.series;
    for (QLegendMarker* m : chart()->legend()->markers(ser))
        connect(m, &QLegendMarker::clicked, this, [ser, this] {
            ser->setVisible(!ser->isVisible());
            for (QLegendMarker* mk : chart()->legend()->markers(ser)) {
                mk->setVisible(true);
                QFont f = mk->font();
                f.setStrikeOut(!ser->isVisible());
                mk->setFont(f);
            }
            dirty_ = true;
        });
    lines_.push_back(l);
    dirty_ = true;
    applyPens();
}

void TimeSeriesPlot::addBand(const BandSpec& b) {
    Band band{b, new QLineSeries(this), new QLineSeries(this), nullptr};
    band.area = new QAreaSeries(band.upper, band.lower);
    band.area->setName(b.name);
    band.area->setUseOpenGL(false);
    chart()->addSeries(band.area);
    band.area->attachAxis(x_);
    band.area->attachAxis(yAxis(b.side) ? yAxis(b.side) : yLeft_);
    bands_.push_back(band);
    dirty_ = true;
    applyPens();
}

void TimeSeriesPlot::applyPens() {
    for (const Line& l : lines_) {
        QPen pen(seriesColor(l.spec.color, look_.dark), look_.lineWidth, l.spec.style);
        pen.setCosmetic(true);
        l.series->setPen(pen);
    }
    for (const Band& b : bands_) {
        QColor c = seriesColor(b.spec.color, look_.dark);
        QColor fill = c;
        fill.setAlpha(look_.dark ? 80 : 60);
        b.area->setBrush(fill);
        c.setAlpha(110);
        b.area->setPen(QPen(c, 0.8));
    }
}

void TimeSeriesPlot::setAppearance(const PlotAppearance& a) {
    look_ = a;
    styleChart(chart(), a);
    applyRenderHints(this, a);
    overlay_->setDark(a.dark);
    applyPens();
    dirty_ = true;
}

void TimeSeriesPlot::setTimeWindow(double seconds) {
    window_s_ = seconds > 0 && std::isfinite(seconds) ? seconds : 0.0;
    dirty_ = true;
}

void TimeSeriesPlot::setFollow(bool on) {
    if (follow_ == on) return;
    follow_ = on;
    dirty_ = true;
    emit followChanged(on);
    if (on) refresh();
}

void TimeSeriesPlot::freezeAt(double t0, double t1) {
    if (!(t1 > t0) || !std::isfinite(t0) || !std::isfinite(t1)) return;
    t0_ = t0;
    t1_ = t1;
    dirty_ = true;
    if (follow_) {
        follow_ = false;
        emit followChanged(false);
    }
}

void TimeSeriesPlot::setViewRange(double t0, double t1) {
    freezeAt(t0, t1);
    refresh();
}

void TimeSeriesPlot::setAxisMode(AxisSide side, AxisMode m) {
    AxisScaler& s = axis(side);
    if (m == AxisMode::Fixed) {
        if (QValueAxis* ax = yAxis(side)) s.setFixed(ax->min(), ax->max());
    } else {
        s.setMode(m);
    }
    dirty_ = true;
    refresh();
}

void TimeSeriesPlot::resetExpand() {
    scalers_[0].reset();
    scalers_[1].reset();
    dirty_ = true;
}

void TimeSeriesPlot::setCursorAt(int which, double t_s) {
    overlay_->setCursor(which, std::isfinite(t_s) ? snapTime(t_s) : kNaN);
    updateReadout();
}

double TimeSeriesPlot::cursorAt(int which) const { return overlay_->cursor(which); }

void TimeSeriesPlot::clearCursors() {
    overlay_->setCursor(0, kNaN);
    overlay_->setCursor(1, kNaN);
    updateReadout();
}

QString TimeSeriesPlot::readout() const { return overlay_->readoutText(); }

QRectF TimeSeriesPlot::plotAreaScene() const { return chart()->mapRectToScene(chart()->plotArea()); }

double TimeSeriesPlot::timeAtX(double x) const {
    const QRectF a = plotAreaScene();
    if (a.width() <= 0) return t0_;
    return t0_ + (x - a.left()) / a.width() * (t1_ - t0_);
}

double TimeSeriesPlot::valueAtY(AxisSide side, double y) const {
    const QRectF a = plotAreaScene();
    const QValueAxis* ax = yAxis(side);
    if (!ax || a.height() <= 0) return kNaN;
    return ax->max() - (y - a.top()) / a.height() * (ax->max() - ax->min());
}

double TimeSeriesPlot::snapTime(double t) const {
    double best = t, bestD = INFINITY;
    for (const Line& l : lines_) {
        if (!l.spec.table || l.spec.table->empty()) continue;
        const double ts = l.spec.table->time(l.spec.table->nearest(t));
        if (std::abs(ts - t) < bestD) {
            bestD = std::abs(ts - t);
            best = ts;
        }
    }
    return best;
}

void TimeSeriesPlot::updateReadout() {
    auto valuesAt = [&](double t) {
        std::vector<double> v;
        for (const Line& l : lines_) {
            const SampleTable* tab = l.spec.table;
            v.push_back(tab && !tab->empty() ? double(tab->value(tab->nearest(t), l.spec.column)) : kNaN);
        }
        return v;
    };
    const double a = overlay_->cursor(0), b = overlay_->cursor(1), h = overlay_->hover();
    QStringList rows;
    auto row = [&](const QString& label, double t) {
        const auto v = valuesAt(t);
        QString s = QStringLiteral("<b>%1</b> t %2 s").arg(label, fmtValue(t));
        for (std::size_t i = 0; i < lines_.size(); ++i)
            s += QStringLiteral(" · %1 %2").arg(lines_[i].spec.name.toHtmlEscaped(), fmtValue(v[i]));
        rows << s;
    };
    if (std::isfinite(h)) row(QStringLiteral("·"), h);
    if (std::isfinite(a)) row(QStringLiteral("A"), a);
    if (std::isfinite(b)) row(QStringLiteral("B"), b);
    if (std::isfinite(a) && std::isfinite(b)) {
        const auto va = valuesAt(a), vb = valuesAt(b);
        QString s = QStringLiteral("<b>Δ</b> t %1 s").arg(fmtValue(b - a));
        for (std::size_t i = 0; i < lines_.size(); ++i)
            s += QStringLiteral(" · Δ%1 %2").arg(lines_[i].spec.name.toHtmlEscaped(), fmtValue(vb[i] - va[i]));
        rows << s;
    }
    overlay_->setReadout(rows.join(QStringLiteral("<br>")));
}

void TimeSeriesPlot::refresh() {
    if (!isVisible() && frames_ > 0 && !dirty_) return;
    // The visible time range.
    double first = INFINITY, last = -INFINITY;
    std::vector<std::uint64_t> versions;
    versions.reserve(lines_.size() + bands_.size());
    auto see = [&](const SampleTable* t) {
        versions.push_back(t ? t->version() : 0);
        if (!t || t->empty()) return;
        first = std::min(first, t->firstTime());
        last = std::max(last, t->lastTime());
    };
    for (const Line& l : lines_) see(l.spec.table);
    for (const Band& b : bands_) see(b.spec.table);
    if (!std::isfinite(first)) first = last = 0.0;
    if (follow_) {
        if (window_s_ > 0) {
            t1_ = std::max(last, first + window_s_);
            t0_ = t1_ - window_s_;
        } else {
            t0_ = first;
            t1_ = std::max(last, first + 1e-3);
        }
    }
    const QRectF area = plotAreaScene();
    const std::uint64_t ev = events_ ? events_->version() : 0;
    if (!dirty_ && versions == lastVersions_ && ev == lastEvents_ && area.size() == lastArea_) return;
    dirty_ = false;
    lastVersions_ = std::move(versions);
    lastEvents_ = ev;
    lastArea_ = area.size();

    const int px = std::max(50, int(area.width()));
    double lo[2] = {kNaN, kNaN}, hi[2] = {kNaN, kNaN};
    pointsDrawn_ = 0;
    for (Line& l : lines_) {
        QList<QPointF> pts;
        if (l.spec.table) pts = decimateMinMax(*l.spec.table, l.spec.column, t0_, t1_, px);
        if (l.series->isVisible()) extend(pts, lo[int(l.spec.side)], hi[int(l.spec.side)]);
        pointsDrawn_ += pts.size();
        l.series->replace(pts);
    }
    for (Band& b : bands_) {
        QList<QPointF> up, dn;
        if (const SampleTable* tab = b.spec.table) {
            const int c = b.spec.centerColumn, sd = b.spec.sdColumn;
            const double k = b.spec.k;
            up = decimateMinMaxBy(*tab, t0_, t1_, px, [&](std::size_t i) {
                return double(tab->value(i, c)) + k * double(tab->value(i, sd));
            });
            dn = decimateMinMaxBy(*tab, t0_, t1_, px, [&](std::size_t i) {
                return double(tab->value(i, c)) - k * double(tab->value(i, sd));
            });
        }
        if (b.area->isVisible()) {
            extend(up, lo[int(b.spec.side)], hi[int(b.spec.side)]);
            extend(dn, lo[int(b.spec.side)], hi[int(b.spec.side)]);
        }
        pointsDrawn_ += up.size() + dn.size();
        b.upper->replace(up);
        b.lower->replace(dn);
    }
    setNiceRange(x_, t0_, t1_, 6);
    for (int s = 0; s < 2; ++s) {
        QValueAxis* ax = yAxis(AxisSide(s));
        if (!ax) continue;
        scalers_[s].update(lo[s], hi[s]);
        setNiceRange(ax, scalers_[s].lo(), scalers_[s].hi(), 4);
    }
    // The markers' copy only when the log changed (it holds every event of the run).
    if (events_ && ev != markersVersion_) {
        overlay_->setMarkers(events_->events());
        markersVersion_ = ev;
    }
    overlay_->layout(plotAreaScene(), t0_, t1_);
    ++frames_;
}

void TimeSeriesPlot::resizeEvent(QResizeEvent* e) {
    QChartView::resizeEvent(e);
    dirty_ = true;
    overlay_->layout(plotAreaScene(), t0_, t1_);
}

void TimeSeriesPlot::showEvent(QShowEvent* e) {
    QChartView::showEvent(e);
    dirty_ = true;
}

void TimeSeriesPlot::wheelEvent(QWheelEvent* e) {
    const double steps = e->angleDelta().y() / 120.0;
    if (steps == 0) return;
    const double f = std::pow(0.8, steps);
    const QPointF scenePos = mapToScene(e->position().toPoint());
    if (e->modifiers() & Qt::ControlModifier) {
        const AxisSide side = (e->modifiers() & Qt::ShiftModifier) && yRight_ ? AxisSide::Right : AxisSide::Left;
        QValueAxis* ax = yAxis(side);
        const double v = valueAtY(side, scenePos.y());
        if (ax && std::isfinite(v)) {
            axis(side).setFixed(v - (v - ax->min()) * f, v + (ax->max() - v) * f);
            dirty_ = true;
            refresh();
        }
    } else {
        const double t = timeAtX(scenePos.x());
        freezeAt(t - (t - t0_) * f, t + (t1_ - t) * f);
        refresh();
        emit viewRangeChanged(t0_, t1_);
    }
    e->accept();
}

void TimeSeriesPlot::mousePressEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton) {
        pressed_ = true;
        dragging_ = false;
        pressPos_ = e->pos();
        pressT0_ = t0_;
        pressT1_ = t1_;
        e->accept();
        return;
    }
    QChartView::mousePressEvent(e);
}

void TimeSeriesPlot::mouseMoveEvent(QMouseEvent* e) {
    if (pressed_ && (e->buttons() & Qt::LeftButton)) {
        if (!dragging_ && (e->pos() - pressPos_).manhattanLength() > 4) dragging_ = true;
        if (dragging_) {
            const QRectF a = plotAreaScene();
            const double dt = a.width() > 0 ? (e->pos().x() - pressPos_.x()) / a.width() * (pressT1_ - pressT0_) : 0;
            freezeAt(pressT0_ - dt, pressT1_ - dt);
            refresh();
            emit viewRangeChanged(t0_, t1_);
        }
        e->accept();
        return;
    }
    const QPointF sp = mapToScene(e->pos());
    if (plotAreaScene().contains(sp)) overlay_->setHover(snapTime(timeAtX(sp.x())));
    else overlay_->setHover(kNaN);
    updateReadout();
    QChartView::mouseMoveEvent(e);
}

void TimeSeriesPlot::mouseReleaseEvent(QMouseEvent* e) {
    if (e->button() == Qt::LeftButton && pressed_) {
        pressed_ = false;
        if (!dragging_) {
            const QPointF sp = mapToScene(e->pos());
            if (plotAreaScene().contains(sp))
                setCursorAt((e->modifiers() & Qt::ShiftModifier) ? 1 : 0, timeAtX(sp.x()));
        }
        dragging_ = false;
        e->accept();
        return;
    }
    QChartView::mouseReleaseEvent(e);
}

void TimeSeriesPlot::mouseDoubleClickEvent(QMouseEvent* e) {
    setFollow(true);
    e->accept();
}

void TimeSeriesPlot::leaveEvent(QEvent* e) {
    overlay_->setHover(kNaN);
    updateReadout();
    QChartView::leaveEvent(e);
}

void TimeSeriesPlot::contextMenuEvent(QContextMenuEvent* e) {
    QMenu menu(this);
    QAction* follow = menu.addAction(tr("Follow live data"));
    follow->setCheckable(true);
    follow->setChecked(follow_);
    connect(follow, &QAction::toggled, this, [this](bool on) {
        if (on) setFollow(true);
        else freezeAt(t0_, t1_);
    });
    auto axisMenu = [&](const QString& name, AxisSide side) {
        QMenu* m = menu.addMenu(name);
        for (auto [label, mode] : {std::pair{tr("Autoscale"), AxisMode::Auto},
                                   std::pair{tr("Expand only"), AxisMode::ExpandOnly},
                                   std::pair{tr("Fixed (current range)"), AxisMode::Fixed}}) {
            QAction* a = m->addAction(label);
            a->setCheckable(true);
            a->setChecked(axis(side).mode() == mode);
            connect(a, &QAction::triggered, this, [this, side, mode = mode] { setAxisMode(side, mode); });
        }
    };
    axisMenu(tr("Left axis"), AxisSide::Left);
    if (yRight_) axisMenu(tr("Right axis"), AxisSide::Right);
    menu.addAction(tr("Clear cursors"), this, &TimeSeriesPlot::clearCursors);
    menu.addSeparator();
    menu.addAction(tr("Export as PNG or SVG…"), this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export plot"), title_ + QStringLiteral(".png"),
                                                          tr("PNG image (*.png);;SVG drawing (*.svg)"));
        if (!path.isEmpty()) exportTo(path);
    });
    menu.exec(e->globalPos());
}

QString TimeSeriesPlot::exportTo(const QString& path) {
    dirty_ = true;
    refresh();
    return exportWidget(this, path, title_);
}

QJsonObject TimeSeriesPlot::saveState() const {
    QJsonObject o;
    o[QStringLiteral("window_s")] = window_s_;
    o[QStringLiteral("follow")] = follow_;
    if (!follow_) o[QStringLiteral("range")] = QJsonArray{t0_, t1_};
    o[QStringLiteral("left")] = scalers_[0].toJson();
    if (yRight_) o[QStringLiteral("right")] = scalers_[1].toJson();
    QJsonArray hidden;
    for (const Line& l : lines_)
        if (!l.series->isVisible()) hidden.append(l.spec.name);
    if (!hidden.isEmpty()) o[QStringLiteral("hidden")] = hidden;
    return o;
}

void TimeSeriesPlot::restoreState(const QJsonObject& o) {
    if (o.contains(QStringLiteral("window_s"))) setTimeWindow(o.value(QStringLiteral("window_s")).toDouble(30));
    scalers_[0].fromJson(o.value(QStringLiteral("left")).toObject());
    if (yRight_) scalers_[1].fromJson(o.value(QStringLiteral("right")).toObject());
    const QJsonArray hidden = o.value(QStringLiteral("hidden")).toArray();
    for (Line& l : lines_) l.series->setVisible(!hidden.contains(l.spec.name));
    const QJsonArray r = o.value(QStringLiteral("range")).toArray();
    if (!o.value(QStringLiteral("follow")).toBool(true) && r.size() == 2) freezeAt(r[0].toDouble(), r[1].toDouble());
    else setFollow(true);
    dirty_ = true;
}

} // namespace sma::ui
