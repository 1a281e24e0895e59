#include "widgets/plot/chart_style.h"

#include <QAbstractAxis>
#include <QChart>
#include <QChartView>
#include <QGraphicsLayout>
#include <QLegend>

namespace sma::ui {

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
    view->setRenderHint(QPainter::Antialiasing, true);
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
