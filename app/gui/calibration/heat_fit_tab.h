#pragma once
// Heat-transfer fit (thesis 4.4.4, Table 4.1, Fig. 4.19): a recording with the wire voltage and
// the measured displacement, the parameter set to start from and the rig; cal::fitHeatTransfer
// (Nelder-Mead on objective 4.4, open loop) runs on a worker thread with a progress bar, the
// objective per iteration drawn live (Fig. 4.19a) and Cancel; then the before/after displacement
// against the measured one (Fig. 4.19b) and the fitted coefficients. "Apply to parameter set…"
// writes the fitted convection into a NEW file (cal::applyHeatFit + writeCalibratedParams).
#include <QElapsedTimer>

#include <memory>
#include <optional>

#include "app/gui/calibration/calibration_job_tab.h"
#include "calibration/heat_fit.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QLineSeries;
class QPushButton;
class QTableWidget;

namespace sma::gui {

class CalibrationChart;
class ParamsPicker;
class SystemChoice;

class HeatFitTab : public CalibrationJobTab {
    Q_OBJECT
public:
    explicit HeatFitTab(QWidget* parent = nullptr);

    bool openRecording(const QString& path);  // false: the message names the file and what is missing
    void setSystem(SystemKind k);
    QString applyTo(const QString& outPath);  // error text, empty on success

    const std::optional<cal::HeatFitResult>& result() const { return result_; }
    QString resultText() const override;
    ParamsPicker* paramsPicker() const { return params_; }
    QTableWidget* coefficientTable() const { return coeffs_; }
    CalibrationChart* objectiveChart() const { return objective_; }
    CalibrationChart* overlayChart() const { return overlay_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void parameterFileWritten(const QString& path);

private:
    Job prepare() override;
    void clearResult() override;
    void onProgress(const cal::CalibrationProgress& p) override;
    void onCancelled() override;
    void showFit();
    void plotOverlay();
    void showCoefficients();

    QLabel* file_;
    ParamsPicker* params_;
    SystemChoice* system_;
    QComboBox* start_;
    QPushButton* apply_;
    QTableWidget* coeffs_;
    CalibrationChart *objective_, *overlay_;
    QLineSeries* liveObjective_ = nullptr;
    QList<QPointF> livePoints_;
    QElapsedTimer sinceRedraw_;
    QString path_;
    std::shared_ptr<const cal::HeatFitInput> input_;
    Recording recMeta_;  // the recording's metadata (system), without its data
    std::optional<cal::HeatFitResult> result_;
    MaterialParams fitParams_;  // the set and its spec the result was fitted from
    QString fitSpec_;
};

} // namespace sma::gui
