#pragma once
// Heat-transfer fit (thesis 4.4.4, Table 4.1, Fig. 4.19): a recording with the wire voltage and
// the measured displacement, the parameter set to start from and the rig; cal::fitHeatTransfer
// (Nelder-Mead on objective 4.4, open loop) runs on a worker thread with a progress bar, the
// objective per iteration drawn live (Fig. 4.19a) and Cancel; then the before/after displacement
// against the measured one (Fig. 4.19b) and the fitted coefficients. "Apply to parameter set…"
// writes the fitted convection into a NEW file (cal::applyHeatFit + writeCalibratedParams).
#include <QElapsedTimer>
#include <QWidget>

#include <memory>
#include <optional>

#include "calibration/heat_fit.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QLineSeries;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace sma::gui {

class CalibrationChart;
class CalibrationRunner;
class ParamsPicker;
class StatusMessage;
class SystemChoice;

class HeatFitTab : public QWidget {
    Q_OBJECT
public:
    explicit HeatFitTab(QWidget* parent = nullptr);
    ~HeatFitTab() override;

    bool openRecording(const QString& path);  // false: the message names the file and what is missing
    void setSystem(SystemKind k);
    bool run();
    void cancel();
    bool isRunning() const;
    QString applyTo(const QString& outPath);  // error text, empty on success

    const std::optional<cal::HeatFitResult>& result() const { return result_; }
    int progressReports() const { return reports_; }
    QString resultText() const;
    StatusMessage* message() const { return msg_; }
    QProgressBar* progressBar() const { return progress_; }
    ParamsPicker* paramsPicker() const { return params_; }
    QTableWidget* coefficientTable() const { return coeffs_; }
    CalibrationChart* objectiveChart() const { return objective_; }
    CalibrationChart* overlayChart() const { return overlay_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void parameterFileWritten(const QString& path);
    void finished(bool cancelled, const QString& error);

private:
    void onProgress(const cal::CalibrationProgress& p);
    void onFinished(bool cancelled, const QString& error);
    void plotOverlay();
    void showCoefficients();

    QLabel *file_, *stage_, *summary_;
    ParamsPicker* params_;
    SystemChoice* system_;
    QComboBox* start_;
    QPushButton *run_, *cancel_, *apply_;
    QProgressBar* progress_;
    QTableWidget* coeffs_;
    StatusMessage* msg_;
    CalibrationChart *objective_, *overlay_;
    QLineSeries* liveObjective_ = nullptr;
    QList<QPointF> livePoints_;
    QElapsedTimer sinceRedraw_;
    int reports_ = 0;
    CalibrationRunner* runner_;
    QString path_;
    std::shared_ptr<const cal::HeatFitInput> input_;
    Recording recMeta_;  // the recording's metadata (system), without its data
    std::shared_ptr<cal::HeatFitResult> pending_;
    std::optional<cal::HeatFitResult> result_;
    MaterialParams fitParams_;  // the set and its spec the result was fitted from
    QString fitSpec_;
};

} // namespace sma::gui
