#pragma once
// Wire calibration (`calibrate wire`, docs/calibration.md "Calibrating the wire"): one or more
// recordings with the laser, the set to start from and the rig; cal::fitWire (Levenberg-Marquardt
// on R and the displacement, both resistance models) runs on a worker thread with a progress bar
// and Cancel; then every parameter with its 95 % interval and whether the records identify it,
// the chosen resistance model, and the first recording's R and displacement before and after.
// "Apply to parameter set…" writes a NEW file (cal::applyWireFit + writeCalibratedParams).
#include <QStringList>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

#include "calibration/wire_fit.h"
#include "widgets/plot/plot_palette.h"

class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace sma::gui {

class CalibrationChart;
class CalibrationRunner;
class ParamsPicker;
class StatusMessage;
class SystemChoice;

class WireFitTab : public QWidget {
    Q_OBJECT
public:
    explicit WireFitTab(QWidget* parent = nullptr);
    ~WireFitTab() override;

    bool openRecordings(const QStringList& paths);  // false: the message names the file and what is missing
    void setSystem(SystemKind k);
    bool run();
    void cancel();
    bool isRunning() const;
    QString applyTo(const QString& outPath);  // error text, empty on success

    const std::optional<cal::WireFitResult>& result() const { return result_; }
    int progressReports() const { return reports_; }
    QString resultText() const;
    StatusMessage* message() const { return msg_; }
    QProgressBar* progressBar() const { return progress_; }
    ParamsPicker* paramsPicker() const { return params_; }
    QTableWidget* parameterTable() const { return table_; }
    CalibrationChart* resistanceChart() const { return resistance_; }
    CalibrationChart* displacementChart() const { return displacement_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void parameterFileWritten(const QString& path);
    void finished(bool cancelled, const QString& error);

private:
    void onProgress(const cal::CalibrationProgress& p);
    void onFinished(bool cancelled, const QString& error);
    void plotOverlay();
    void showParameters();

    QLabel *files_, *stage_, *summary_;
    ParamsPicker* params_;
    SystemChoice* system_;
    QPushButton *run_, *cancel_, *apply_;
    QProgressBar* progress_;
    QTableWidget* table_;
    StatusMessage* msg_;
    CalibrationChart *resistance_, *displacement_;
    int reports_ = 0;
    CalibrationRunner* runner_;
    QStringList paths_;
    std::shared_ptr<const std::vector<cal::WireFitInput>> inputs_;
    Recording recMeta_;  // the first recording's metadata (system), without its data
    std::shared_ptr<cal::WireFitResult> pending_;
    std::optional<cal::WireFitResult> result_;
    MaterialParams fitParams_;
    QString fitSpec_;
};

} // namespace sma::gui
