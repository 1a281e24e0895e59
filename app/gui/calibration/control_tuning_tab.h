#pragma once
// The displacement controller's gains (issue 23, docs/control.md, "Gains"): the GUI's
// `smasense-cli calibrate control`. A Nelder-Mead search over Kp, Ki, Kd (ctrl::tuneGains) on the
// simulated rig for the chosen parameter set and system, on a worker thread with progress and
// Cancel; the cost of every closed-loop run drawn live; the figures on the reporting seeds; "Save
// gains file…" writes the gains for the Control tab's "Load gains…" or `run --gains FILE`.
#include <memory>
#include <optional>

#include "app/gui/calibration/calibration_job_tab.h"
#include "control/gain_tuning.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QPushButton;
class QScatterSeries;
class QSpinBox;

namespace sma::gui {

class CalibrationChart;
class ParamsPicker;
class SystemChoice;

class ControlTuningTab : public CalibrationJobTab {
    Q_OBJECT
public:
    explicit ControlTuningTab(QWidget* parent = nullptr);

    void setEvaluations(int n);
    void setCost(const QString& cost);  // "steps" or "targets" (calibrate control --cost)
    // The search's seeds and cost as the form sets them (feedback and run count are set by run()).
    ctrl::GainTuningOptions options() const;
    // Writes the found gains as a gains file; returns the error (empty: written).
    QString saveTo(const QString& path);

    const std::optional<ctrl::GainTuningResult>& result() const { return result_; }
    QString resultText() const override;
    CalibrationChart* chart() const { return chart_; }
    ParamsPicker* paramsPicker() const { return params_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void gainsFileWritten(const QString& path);

private:
    Job prepare() override;
    void clearResult() override;
    void onProgress(const cal::CalibrationProgress& p) override;

    ParamsPicker* params_;
    SystemChoice* system_;
    QComboBox* feedback_;
    QComboBox* cost_;
    QSpinBox* evaluations_;
    QPushButton* save_;
    CalibrationChart* chart_;
    QScatterSeries* live_ = nullptr;
    QList<QPointF> livePoints_;
    std::optional<ctrl::GainTuningResult> result_;
};

} // namespace sma::gui
