#pragma once
// Wire calibration (`calibrate wire`, docs/calibration.md "Calibrating the wire"): one or more
// recordings with the laser, the set to start from and the rig; cal::fitWire (Levenberg-Marquardt
// on R and the displacement, both resistance models) runs on a worker thread with a progress bar
// and Cancel; then every parameter with its 95 % interval and whether the records identify it,
// the chosen resistance model, and the first recording's R and displacement before and after.
// "Apply to parameter set…" writes a NEW file (cal::applyWireFit + writeCalibratedParams).
#include <QStringList>

#include <memory>
#include <optional>
#include <vector>

#include "app/gui/calibration/calibration_job_tab.h"
#include "calibration/wire_fit.h"
#include "widgets/plot/plot_palette.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace sma::gui {

class CalibrationChart;
class ParamsPicker;
class SystemChoice;

class WireFitTab : public CalibrationJobTab {
    Q_OBJECT
public:
    explicit WireFitTab(QWidget* parent = nullptr);

    bool openRecordings(const QStringList& paths);  // false: the message names the file and what is missing
    void setSystem(SystemKind k);
    QString applyTo(const QString& outPath);  // error text, empty on success

    const std::optional<cal::WireFitResult>& result() const { return result_; }
    QString resultText() const override;
    ParamsPicker* paramsPicker() const { return params_; }
    QTableWidget* parameterTable() const { return table_; }
    CalibrationChart* resistanceChart() const { return resistance_; }
    CalibrationChart* displacementChart() const { return displacement_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void parameterFileWritten(const QString& path);

private:
    Job prepare() override;
    void clearResult() override;
    void onProgress(const cal::CalibrationProgress& p) override;
    void showFit();
    void plotOverlay();
    void showParameters();

    QLabel* files_;
    ParamsPicker* params_;
    SystemChoice* system_;
    QPushButton* apply_;
    QTableWidget* table_;
    CalibrationChart *resistance_, *displacement_;
    QStringList paths_;
    std::shared_ptr<const std::vector<cal::WireFitInput>> inputs_;
    Recording recMeta_;  // the first recording's metadata (system), without its data
    std::optional<cal::WireFitResult> result_;
    MaterialParams fitParams_;
    QString fitSpec_;
};

} // namespace sma::gui
