#pragma once
// The plot every calibration tab draws in: a Qt Charts view over whole vectors (not streamed
// data, so not the live XyPlot), linear or log axes (the q sweep is RMSE vs q on log-log axes,
// Fig. 4.11d; the heat fit's objective per iteration falls over decades, Fig. 4.19a), the app's
// palette and chart style, and "nice" ranges recomputed from whatever the series hold.
#include <QChartView>
#include <QList>
#include <QPointF>

#include <limits>
#include <vector>

#include "widgets/plot/plot_palette.h"

class QAbstractAxis;
class QAbstractSeries;
class QAreaSeries;
class QLineSeries;
class QScatterSeries;
class QXYSeries;

namespace sma::gui {

// (t, y) as chart points, every k-th sample so that at most maxPoints remain (a 60 s recording has
// 6000 samples; a chart needs no more than its pixels), non-finite y left out.
QList<QPointF> decimatedPoints(const std::vector<double>& t, const std::vector<double>& y,
                               std::size_t maxPoints = 3000);

class CalibrationChart : public QChartView {
    Q_OBJECT
public:
    CalibrationChart(const QString& title, const QString& xTitle, const QString& yTitle, bool logX = false,
                     bool logY = false, QWidget* parent = nullptr);

    void clear();
    // color: a ui::colors index. Non-finite points are dropped (and non-positive ones on a log axis).
    QLineSeries* addLine(const QString& name, const QList<QPointF>& pts, int color, Qt::PenStyle style = Qt::SolidLine);
    QScatterSeries* addPoints(const QString& name, const QList<QPointF>& pts, int color, double size = 7.0);
    // A histogram: the step outline of the bins, filled translucent down to y = 0.
    QAreaSeries* addHistogram(const QString& name, double low, double binWidth, const std::vector<std::size_t>& counts,
                              int color);
    // Replaces a series' points (live updates) without rescaling; call rescale() afterwards.
    void setPoints(QXYSeries* s, const QList<QPointF>& pts);
    // Axis ranges over every series, with a 5 % margin (linear) or whole decades (log).
    void rescale();
    void setYMinimum(double lo) { yMin_ = lo; }  // e.g. 0 for a histogram; NaN: none

    void setAppearance(const ui::PlotAppearance& a);
    QString exportTo(const QString& path);
    qsizetype pointCount() const;
    int seriesCount() const { return int(entries_.size()); }
    QString title() const { return title_; }

private:
    struct Entry {
        QAbstractSeries* series;
        int color;
        Qt::PenStyle style;
        enum Kind { Line, Points, Area } kind;
    };
    QList<QPointF> clean(const QList<QPointF>& pts) const;
    void attach(QAbstractSeries* s);
    void applyPens();

    QString title_;
    QAbstractAxis *x_, *y_;
    bool logX_, logY_;
    double yMin_ = std::numeric_limits<double>::quiet_NaN();
    std::vector<Entry> entries_;
    ui::PlotAppearance look_;
};

} // namespace sma::gui
