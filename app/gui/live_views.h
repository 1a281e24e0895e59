#pragma once
// The central plot area: the six time views of a run on one shared time window - applied
// voltage; resistance measured vs predicted; displacement estimated (±2σ band) vs measured;
// temperature and stress; xi and xi_s; innovation and NIS - with the window selector and
// "follow all". Zoom/pan in one view moves all of them (frozen), Follow returns them to the
// live edge. Wiring of widgets only.
#include <QJsonObject>
#include <QWidget>

#include <vector>

#include "widgets/plot/plot_palette.h"

class QComboBox;
class QPushButton;
class QLabel;

namespace sma::ui {
class TimeSeriesPlot;
}

namespace sma::gui {

class LiveData;

class LiveViews : public QWidget {
    Q_OBJECT
public:
    explicit LiveViews(LiveData* liveData, QWidget* parent = nullptr);

    const std::vector<ui::TimeSeriesPlot*>& plots() const { return plots_; }
    ui::TimeSeriesPlot* plot(const QString& title) const;
    void setTimeWindow(double seconds); // <= 0: all
    double timeWindow() const;
    void setAppearance(const ui::PlotAppearance& a);
    void followAll();
    void resetExpand();
    // Exports every view as <dir>/<name>.<ext>; returns the errors (empty: all written).
    QStringList exportAll(const QString& dir, const QString& ext);
    // The visible time range of the first view (for "export visible").
    QPair<double, double> visibleRange() const;

    QJsonObject saveState() const;
    void restoreState(const QJsonObject& o);

public slots:
    void refresh();

private:
    void syncRange(ui::TimeSeriesPlot* from, double t0, double t1);
    std::vector<ui::TimeSeriesPlot*> plots_;
    QComboBox* window_;
    QLabel* hint_;
    bool syncing_ = false;
};

} // namespace sma::gui
