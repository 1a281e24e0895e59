#include "app/gui/calibration/calibration_chart.h"

#include <QAreaSeries>
#include <QLegendMarker>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QScatterSeries>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <limits>

#include "widgets/plot/chart_export.h"
#include "widgets/plot/chart_style.h"

namespace sma::gui {

QList<QPointF> decimatedPoints(const std::vector<double>& t, const std::vector<double>& y, std::size_t maxPoints) {
    QList<QPointF> pts;
    const std::size_t n = std::min(t.size(), y.size());
    const std::size_t stride = std::max<std::size_t>(1, (n + maxPoints - 1) / std::max<std::size_t>(1, maxPoints));
    for (std::size_t i = 0; i < n; i += stride)
        if (std::isfinite(y[i])) pts << QPointF(t[i], y[i]);
    return pts;
}


namespace {
QAbstractAxis* makeAxis(bool log, const QString& title) {
    QAbstractAxis* a;
    if (log) {
        auto* l = new QLogValueAxis;
        l->setBase(10.0);
        l->setLabelFormat(QStringLiteral("%.0e"));
        l->setMinorTickCount(-1);
        a = l;
    } else {
        a = new QValueAxis;
    }
    a->setTitleText(title);
    return a;
}

void setLinear(QValueAxis* ax, double lo, double hi, double floor) {
    if (!(hi >= lo)) {
        lo = 0;
        hi = 1;
    }
    double span = hi - lo;
    if (!(span > 0)) span = std::max(std::abs(lo) * 0.1, 1e-6);
    lo -= 0.05 * span;
    hi += 0.05 * span;
    if (std::isfinite(floor)) lo = std::max(lo, floor);
    ui::setNiceRange(ax, lo, hi, 5);
}

void setLog(QLogValueAxis* ax, double lo, double hi) {
    if (!(lo > 0) || !(hi >= lo)) {
        lo = 1e-3;
        hi = 1;
    }
    double a = std::pow(10.0, std::floor(std::log10(lo) + 1e-9));
    double b = std::pow(10.0, std::ceil(std::log10(hi) - 1e-9));
    if (!(b > a)) b = a * 10;
    ax->setRange(a, b);
    // Qt draws one label per decade; past ~10 decades they overlap, so show every other.
    const int decades = int(std::lround(std::log10(b / a)));
    ax->setMinorTickCount(decades > 6 ? 0 : 8);
}
} // namespace

CalibrationChart::CalibrationChart(const QString& title, const QString& xTitle, const QString& yTitle, bool logX,
                                   bool logY, QWidget* parent)
    : QChartView(new QChart, parent), title_(title), x_(makeAxis(logX, xTitle)), y_(makeAxis(logY, yTitle)),
      logX_(logX), logY_(logY) {
    ui::prepareChartView(this);
    chart()->setTitle(title);
    chart()->addAxis(x_, Qt::AlignBottom);
    chart()->addAxis(y_, Qt::AlignLeft);
    setMinimumSize(260, 200);
    setAppearance(look_);
    rescale();
}

void CalibrationChart::clear() {
    for (const Entry& e : entries_) {
        chart()->removeSeries(e.series);
        delete e.series;
    }
    entries_.clear();
    rescale();
}

QList<QPointF> CalibrationChart::clean(const QList<QPointF>& pts) const {
    QList<QPointF> out;
    out.reserve(pts.size());
    for (const QPointF& p : pts) {
        if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
        if ((logX_ && p.x() <= 0) || (logY_ && p.y() <= 0)) continue;
        out.append(p);
    }
    return out;
}

void CalibrationChart::attach(QAbstractSeries* s) {
    s->setUseOpenGL(false);  // never: it crashes offscreen and gains nothing here
    chart()->addSeries(s);
    s->attachAxis(x_);
    s->attachAxis(y_);
}

QLineSeries* CalibrationChart::addLine(const QString& name, const QList<QPointF>& pts, int color, Qt::PenStyle style) {
    auto* s = new QLineSeries;
    s->setName(name);
    s->replace(clean(pts));
    attach(s);
    entries_.push_back({s, color, style, Entry::Line});
    applyPens();
    return s;
}

QScatterSeries* CalibrationChart::addPoints(const QString& name, const QList<QPointF>& pts, int color, double size) {
    auto* s = new QScatterSeries;
    s->setName(name);
    s->setMarkerSize(size);
    s->replace(clean(pts));
    attach(s);
    entries_.push_back({s, color, Qt::SolidLine, Entry::Points});
    applyPens();
    return s;
}

QAreaSeries* CalibrationChart::addHistogram(const QString& name, double low, double binWidth,
                                            const std::vector<std::size_t>& counts, int color) {
    auto* upper = new QLineSeries;
    QList<QPointF> pts;
    for (std::size_t i = 0; i < counts.size(); ++i) {
        const double a = low + double(i) * binWidth, b = a + binWidth, c = double(counts[i]);
        pts << QPointF(a, i == 0 ? 0.0 : c) << QPointF(a, c) << QPointF(b, c);
    }
    if (!counts.empty()) pts << QPointF(low + double(counts.size()) * binWidth, 0.0);
    upper->replace(clean(pts));
    auto* s = new QAreaSeries(upper);
    upper->setParent(s);  // the area does not own its outline
    s->setName(name);
    attach(s);
    entries_.push_back({s, color, Qt::SolidLine, Entry::Area});
    applyPens();
    return s;
}

void CalibrationChart::setPoints(QXYSeries* s, const QList<QPointF>& pts) { s->replace(clean(pts)); }

void CalibrationChart::rescale() {
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (const Entry& e : entries_) {
        const QXYSeries* xy = e.kind == Entry::Area ? static_cast<QAreaSeries*>(e.series)->upperSeries()
                                                    : static_cast<QXYSeries*>(e.series);
        for (const QPointF& p : xy->points()) {
            xlo = std::min(xlo, p.x());
            xhi = std::max(xhi, p.x());
            ylo = std::min(ylo, p.y());
            yhi = std::max(yhi, p.y());
        }
    }
    if (logX_) setLog(static_cast<QLogValueAxis*>(x_), xlo, xhi);
    else setLinear(static_cast<QValueAxis*>(x_), xlo, xhi, NAN);
    if (logY_) setLog(static_cast<QLogValueAxis*>(y_), ylo, yhi);
    else setLinear(static_cast<QValueAxis*>(y_), ylo, yhi, yMin_);
}

void CalibrationChart::setAppearance(const ui::PlotAppearance& a) {
    look_ = a;
    ui::styleChart(chart(), a);
    ui::applyRenderHints(this, a);
    applyPens();
}

void CalibrationChart::applyPens() {
    for (const Entry& e : entries_) {
        const QColor c = ui::seriesColor(e.color, look_.dark);
        QPen pen(c, e.kind == Entry::Line ? look_.lineWidth * 1.5 : look_.lineWidth);
        pen.setStyle(e.style);
        pen.setCosmetic(true);
        if (e.kind == Entry::Line) {
            static_cast<QLineSeries*>(e.series)->setPen(pen);
        } else if (e.kind == Entry::Points) {
            auto* s = static_cast<QScatterSeries*>(e.series);
            s->setColor(c);
            s->setBorderColor(look_.dark ? QColor(Qt::white) : QColor(Qt::black));
        } else {
            auto* s = static_cast<QAreaSeries*>(e.series);
            QColor fill = c;
            fill.setAlpha(110);
            s->setBrush(fill);
            s->setPen(pen);
        }
    }
}

QString CalibrationChart::exportTo(const QString& path) { return ui::exportWidget(this, path, title_); }

qsizetype CalibrationChart::pointCount() const {
    qsizetype n = 0;
    for (const Entry& e : entries_) {
        const QXYSeries* xy = e.kind == Entry::Area ? static_cast<QAreaSeries*>(e.series)->upperSeries()
                                                    : static_cast<QXYSeries*>(e.series);
        n += xy->count();
    }
    return n;
}

} // namespace sma::gui
