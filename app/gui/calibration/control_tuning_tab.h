#pragma once
// The displacement controller's gains (issue 23, docs/control.md, "Gains"): the GUI's
// `smasense-cli calibrate control`. A Nelder-Mead search over Kp, Ki, Kd (ctrl::tuneGains) on the
// simulated rig for the chosen parameter set and system, on a worker thread with progress and
// Cancel; the cost of every closed-loop run drawn live; the figures on the reporting seeds; "Save
// gains file…" writes the gains for the Control tab's "Load gains…" or `run --gains FILE`.
#include <QWidget>

#include <memory>
#include <optional>

#include "control/gain_tuning.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QScatterSeries;
class QSpinBox;

namespace sma::gui {

class CalibrationChart;
class CalibrationRunner;
class ParamsPicker;
class StatusMessage;
class SystemChoice;

class ControlTuningTab : public QWidget {
    Q_OBJECT
public:
    explicit ControlTuningTab(QWidget* parent = nullptr);
    ~ControlTuningTab() override;

    void setEvaluations(int n);
    void setCost(const QString& cost);  // "steps" or "targets" (calibrate control --cost)
    // The search's seeds and cost as the form sets them (feedback and run count are set by run()).
    ctrl::GainTuningOptions options() const;
    bool run();  // starts the search; false (with the message) if it cannot
    void cancel();
    bool isRunning() const;
    // Writes the found gains as a gains file; returns the error (empty: written).
    QString saveTo(const QString& path);

    const std::optional<ctrl::GainTuningResult>& result() const { return result_; }
    QString resultText() const;
    StatusMessage* message() const { return msg_; }
    CalibrationChart* chart() const { return chart_; }
    ParamsPicker* paramsPicker() const { return params_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void gainsFileWritten(const QString& path);
    void finished(bool cancelled, const QString& error);

private:
    void onFinished(bool cancelled, const QString& error);

    ParamsPicker* params_;
    SystemChoice* system_;
    QComboBox* feedback_;
    QComboBox* cost_;
    QSpinBox* evaluations_;
    QPushButton *run_, *cancel_, *save_;
    QProgressBar* progress_;
    QLabel* summary_;
    StatusMessage* msg_;
    CalibrationChart* chart_;
    QScatterSeries* live_ = nullptr;
    QList<QPointF> livePoints_;
    CalibrationRunner* runner_;
    std::shared_ptr<ctrl::GainTuningResult> pending_;
    std::optional<ctrl::GainTuningResult> result_;
    ctrl::GainTuningOptions resultOptions_;  // what result_ was (is being) tuned with
};

} // namespace sma::gui
