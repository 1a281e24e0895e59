#pragma once
// The Control tab (issue 23, docs/control.md): closed-loop displacement control instead of the
// waveform for the next run. The operator picks the set-point profile (a builtin or a file), the
// feedback (a filter's estimate, the laser, or none), the gains (edited, or loaded from a file
// `smasense-cli calibrate control` wrote), and starts it; the plot shows the set-point, the
// estimated and the measured displacement and the control effort u_ctrl_V live.
#include <QWidget>

#include <optional>

#include "app/session/control_choice.h"
#include "devices/common/sample_blocks.h"
#include "widgets/plot/sample_table.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace sma::ui {
class TimeSeriesPlot;
class SampleTable;
}

namespace sma::gui {

class ControlPanel : public QWidget {
    Q_OBJECT
public:
    // estimates: the session filter's table (LiveData::estimates), for the estimated displacement.
    ControlPanel(const ui::SampleTable* estimates, int estimateDeltaColumn, QWidget* parent = nullptr);

    // The choice for the next run; nullopt with the problem in *error when it cannot be used.
    std::optional<app::ControlChoice> choice(QString* error) const;
    void setChoice(const app::ControlChoice& c);
    ui::TimeSeriesPlot* plot() const { return plot_; }

public slots:
    void addMeasured(const sma::dev::RigBlockPtr& block);
    void clear();
    void refresh();  // the frame clock

signals:
    void startRequested();

private:
    QWidget* buildForm();
    void loadGainsFile();
    void showGains(const ctrl::ControlGains& g);  // into the form (and base_)
    void chooseSetpointFile();
    ctrl::ControlGains gains() const;

    QCheckBox* enabled_ = nullptr;
    QComboBox* setpoint_ = nullptr;
    QComboBox* feedback_ = nullptr;
    QDoubleSpinBox *kp_ = nullptr, *ki_ = nullptr, *kd_ = nullptr, *rate_ = nullptr;
    QDoubleSpinBox *feedForward_ = nullptr, *blend_ = nullptr, *adapt_ = nullptr;
    QDoubleSpinBox *holdAfter_ = nullptr, *holdEnter_ = nullptr, *holdBand_ = nullptr;  // holding a level
    QLabel* gainsFile_ = nullptr;
    QPushButton* start_ = nullptr;
    ctrl::ControlGains base_;  // the loaded file's other fields
    QString gainsPath_;
    ui::SampleTable table_;    // delta_ref_mm, delta_meas_mm, u_ctrl_V from the rig's samples
    ui::TimeSeriesPlot* plot_ = nullptr;
};

} // namespace sma::gui
