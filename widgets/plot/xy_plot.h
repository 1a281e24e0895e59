#pragma once
// An XY view of two columns of streamed data against each other: the hysteresis loops of
// thesis Fig. 4.12c-d (displacement vs voltage, displacement vs resistance), measured and
// estimated. Shows the last N seconds (or everything), thinned to a bounded number of
// points per frame, with a marker on the newest sample; both axes autoscale. Noisy measured
// data is drawn as points (XyStyle::Points): a line through successive noisy samples of a
// slow loop is a tangle that hides the loop.
#include <QChartView>

#include <cstdint>
#include <vector>

#include "widgets/plot/plot_palette.h"
#include "widgets/plot/sample_table.h"

class QXYSeries;
class QScatterSeries;
class QValueAxis;

namespace sma::ui {

enum class XyStyle { Line, Points };

struct XySeriesSpec {
    QString name;
    const SampleTable* table = nullptr;
    int xColumn = -1, yColumn = -1;
    int color = 0;
    XyStyle style = XyStyle::Line;
};

class XyPlot : public QChartView {
    Q_OBJECT
public:
    XyPlot(const QString& title, const QString& xTitle, const QString& yTitle, QWidget* parent = nullptr);
    void addSeries(const XySeriesSpec& s);
    void clearSeries(); // removes every series (the column plotter re-plots)
    void setAxisTitles(const QString& xTitle, const QString& yTitle);
    void setWindow(double seconds); // <= 0: all
    double window() const { return window_s_; }
    // Replay: show [t0, t1] instead of the newest window.
    void setTimeRange(double t0, double t1);
    void followLive();
    void setAppearance(const PlotAppearance& a);
    QString exportTo(const QString& path);
    QString title() const { return title_; }
    qsizetype pointsDrawn() const { return points_; }

    static constexpr int kMaxPoints = 4000;

public slots:
    void refresh();

private:
    struct Entry {
        XySeriesSpec spec;
        QXYSeries* line; // a QLineSeries, or a QScatterSeries for XyStyle::Points
        QScatterSeries* now;
    };
    QString title_;
    QValueAxis *x_, *y_;
    std::vector<Entry> series_;
    double window_s_ = 0.0;
    bool live_ = true;
    double r0_ = 0, r1_ = 0;
    std::vector<std::uint64_t> lastVersions_;
    bool dirty_ = true;
    qsizetype points_ = 0;
    PlotAppearance look_;
};

} // namespace sma::ui
