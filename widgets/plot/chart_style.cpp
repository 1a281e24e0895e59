#include "widgets/plot/chart_style.h"

#include <QAbstractAxis>
#include <QChart>
#include <QChartView>
#include <QGraphicsLayout>
#include <QLegend>
#include <QValueAxis>

#include <cmath>

namespace sma::ui {

void applyRenderHints(QChartView* view, const PlotAppearance& a) {
    view->setRenderHint(QPainter::Antialiasing, a.antialias);
}

void styleChart(QChart* chart, const PlotAppearance& a) {
    const QColor text = textColor(a.dark), grid = gridColor(a.dark), bg = backgroundColor(a.dark);
    chart->setBackgroundBrush(bg);
    chart->setPlotAreaBackgroundVisible(false);
    chart->setTitleBrush(text);
    chart->legend()->setLabelColor(text);
    for (QAbstractAxis* ax : chart->axes()) {
        ax->setLabelsColor(text);
        ax->setTitleBrush(text);
        ax->setGridLineColor(grid);
        ax->setMinorGridLineColor(grid.lighter(a.dark ? 80 : 110));
        ax->setLinePenColor(text);
    }
}

void prepareChartView(QChartView* view) {
    view->setRenderHint(QPainter::Antialiasing, false);
    view->setRubberBand(QChartView::NoRubberBand);
    view->setMinimumSize(160, 120);
    if (QChart* c = view->chart()) {
        c->setAnimationOptions(QChart::NoAnimation);
        c->setMargins(QMargins(4, 4, 4, 4));
        c->layout()->setContentsMargins(0, 0, 0, 0);
        c->setBackgroundRoundness(0);
        c->legend()->setAlignment(Qt::AlignTop);
    }
}

} // namespace sma::ui

namespace sma::ui {

void setNiceRange(QValueAxis* axis, double lo, double hi, int target) {
    const double span = hi - lo;
    if (!(span > 0) || !std::isfinite(span) || !std::isfinite(lo)) return;
    const double raw = span / std::max(2, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / mag;
    const double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
    // The axis lays its ticks out on every change, so the order matters: never a new wide
    // range with the old fine step (millions of tick items) - set whichever makes fewer first.
    const bool dynamic = axis->tickType() == QValueAxis::TicksDynamic;
    const bool coarser = !dynamic || step >= axis->tickInterval();
    auto setStep = [&] {
        if (dynamic && axis->tickInterval() == step) return;
        axis->setTickAnchor(0.0);
        axis->setTickInterval(step);
        const int decimals = std::max(0, int(-std::floor(std::log10(step) + 1e-9)));
        axis->setLabelFormat(QStringLiteral("%.%1f").arg(decimals));
        axis->setTickType(QValueAxis::TicksDynamic);
    };
    if (coarser) {
        setStep();
        axis->setRange(lo, hi);
    } else {
        axis->setRange(lo, hi);
        setStep();
    }
}

} // namespace sma::ui
