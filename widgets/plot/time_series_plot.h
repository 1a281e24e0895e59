#pragma once
// A live time plot: series read from SampleTables, redrawn by refresh() (the ~30 Hz frame
// clock), one replace() per series per frame with min/max decimation to ~2 points per pixel
// column. While the run streams the operator can freeze the view (wheel zooms time, Ctrl +
// wheel zooms the left value axis, Ctrl + Shift + wheel the right one, drag pans) and
// double-click (or "Follow") returns to the live edge. A click places cursor A, Shift +
// click cursor B; the readout shows both, Δt and Δvalue, and the hover readout snaps to the
// nearest sample. Event markers, a ±k·sd band, per-axis autoscale / expand-only / fixed.
#include <QChartView>
#include <QJsonObject>
#include <QPair>
#include <QPointer>

#include <cstdint>
#include <vector>

#include "widgets/plot/axis_scaler.h"
#include "widgets/plot/event_log.h"
#include "widgets/plot/plot_palette.h"
#include "widgets/plot/sample_table.h"

class QAreaSeries;
class QLineSeries;
class QValueAxis;

namespace sma::ui {

class PlotOverlay;

enum class AxisSide { Left = 0, Right = 1 };

struct SeriesSpec {
    QString name;                     // legend text, with the unit
    const SampleTable* table = nullptr;
    int column = -1;
    int color = 0;                    // palette index (plot_palette.h)
    AxisSide side = AxisSide::Left;
    Qt::PenStyle style = Qt::SolidLine;
};

// center ± k·sd of two columns of one table, shaded.
struct BandSpec {
    QString name;
    const SampleTable* table = nullptr;
    int centerColumn = -1, sdColumn = -1;
    double k = 2.0;
    int color = 0;
    AxisSide side = AxisSide::Left;
};

class TimeSeriesPlot : public QChartView {
    Q_OBJECT
public:
    TimeSeriesPlot(const QString& title, const QString& leftAxisTitle, const QString& rightAxisTitle = {},
                   QWidget* parent = nullptr);
    ~TimeSeriesPlot() override;

    void addSeries(const SeriesSpec& s);
    void addBand(const BandSpec& b);
    void setEvents(const EventLog* log) { events_ = log; dirty_ = true; markersVersion_ = ~0ull; }
    QString title() const { return title_; }

    void setTimeWindow(double seconds); // <= 0: everything the tables hold
    double timeWindow() const { return window_s_; }
    bool following() const { return follow_; }
    void setFollow(bool on);
    void setViewRange(double t0, double t1); // freezes there
    QPair<double, double> viewRange() const { return {t0_, t1_}; }

    AxisScaler& axis(AxisSide side) { return scalers_[int(side)]; }
    void setAxisMode(AxisSide side, AxisMode m);
    void resetExpand(); // a new run: expand-only axes start over

    void setCursorAt(int which, double t_s); // 0 = A, 1 = B; NaN removes it
    double cursorAt(int which) const;
    void clearCursors();
    QString readout() const;

    void setAppearance(const PlotAppearance& a);
    QString exportTo(const QString& path); // .png or .svg; empty on success, else the error

    QJsonObject saveState() const;
    void restoreState(const QJsonObject& o);

    qsizetype pointsDrawn() const { return pointsDrawn_; } // all series, last frame
    const PlotOverlay* overlay() const { return overlay_; }
    std::uint64_t framesDrawn() const { return frames_; }

public slots:
    void refresh();

signals:
    void followChanged(bool following);
    void viewRangeChanged(double t0, double t1); // the operator zoomed or panned

protected:
    void wheelEvent(QWheelEvent* e) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void mouseDoubleClickEvent(QMouseEvent* e) override;
    void leaveEvent(QEvent* e) override;
    void contextMenuEvent(QContextMenuEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;
    void showEvent(QShowEvent* e) override;

private:
    struct Line {
        SeriesSpec spec;
        QLineSeries* series = nullptr;
    };
    struct Band {
        BandSpec spec;
        QLineSeries *upper = nullptr, *lower = nullptr;
        QAreaSeries* area = nullptr;
    };
    QRectF plotAreaScene() const;
    double timeAtX(double x) const;
    double valueAtY(AxisSide side, double y) const;
    double snapTime(double t) const;
    void updateReadout();
    void applyPens();
    void freezeAt(double t0, double t1);
    QValueAxis* yAxis(AxisSide side) const { return side == AxisSide::Left ? yLeft_ : yRight_; }

    QString title_;
    QValueAxis* x_;
    QValueAxis* yLeft_;
    QValueAxis* yRight_ = nullptr;
    std::vector<Line> lines_;
    std::vector<Band> bands_;
    AxisScaler scalers_[2];
    const EventLog* events_ = nullptr;
    PlotOverlay* overlay_;
    PlotAppearance look_;

    double window_s_ = 30.0;
    bool follow_ = true;
    double t0_ = 0.0, t1_ = 1.0;
    bool dirty_ = true;
    std::vector<std::uint64_t> lastVersions_;
    std::uint64_t lastEvents_ = ~0ull;
    std::uint64_t markersVersion_ = ~0ull; // the events version the overlay has
    QSizeF lastArea_;
    qsizetype pointsDrawn_ = 0;
    std::uint64_t frames_ = 0;

    QPoint pressPos_;
    bool pressed_ = false, dragging_ = false;
    double pressT0_ = 0, pressT1_ = 0;
};

} // namespace sma::ui
