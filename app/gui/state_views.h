#pragma once
// The state-space views, in tabs: the phase diagram with the estimated trajectory, and the
// hysteresis loops of thesis Fig. 4.12c-d (displacement vs voltage, vs resistance),
// measured and estimated. Replay restricts them to the selected time range.
#include <QJsonObject>
#include <QTabWidget>

#include "model/material_params.h"
#include "widgets/plot/plot_palette.h"

namespace sma::ui {
class PhaseDiagramView;
class XyPlot;
} // namespace sma::ui

class QDoubleSpinBox;
class QLabel;

namespace sma::gui {

class LiveData;

class StateViews : public QTabWidget {
    Q_OBJECT
public:
    explicit StateViews(LiveData* liveData, QWidget* parent = nullptr);
    ui::PhaseDiagramView* phase() const { return phase_; }
    ui::XyPlot* deltaVsVoltage() const { return deltaVsVoltage_; }
    ui::XyPlot* deltaVsResistance() const { return deltaVsResistance_; }

    void setMaterial(const SmaMaterial& m);
    void setAppearance(const ui::PlotAppearance& a);
    void setTimeRange(double t0, double t1); // replay
    void followLive();
    QStringList exportAll(const QString& dir, const QString& ext);

    QJsonObject saveState() const;
    void restoreState(const QJsonObject& o);
    QSize sizeHint() const override { return {540, 700}; } // the dock's first width

public slots:
    void refresh();

private:
    ui::PhaseDiagramView* phase_;
    ui::XyPlot *deltaVsVoltage_, *deltaVsResistance_;
    QDoubleSpinBox* trail_;
    QDoubleSpinBox* loopWindow_;
    QLabel* overlap_;
};

} // namespace sma::gui
