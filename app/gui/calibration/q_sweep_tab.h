#pragma once
// Process-noise sweep (thesis 4.3.3b, 4.4.3, Figs. 4.11c-d): runs the chosen filter over a
// recording with measured displacement for each q of a log grid (cal::sweepQ, both cores) on a
// worker thread, with progress and Cancel; RMSE vs q on log axes, the best q marked.
// "Use in the filter" emits processNoiseChosen(best q) for the filter panel.
#include <memory>
#include <optional>

#include "app/gui/calibration/calibration_job_tab.h"
#include "calibration/q_sweep.h"
#include "io/recording_data.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QPushButton;
class QScatterSeries;
class QSpinBox;

namespace sma::ui {
class NumberEdit;
}

namespace sma::gui {

class CalibrationChart;
class ParamsPicker;
class SystemChoice;

class QSweepTab : public CalibrationJobTab {
    Q_OBJECT
public:
    explicit QSweepTab(QWidget* parent = nullptr);

    bool openRecording(const QString& path);
    void setFilter(const QString& name);
    void setGrid(double qMin, double qMax, int perDecade);
    void useBestQ();  // emits processNoiseChosen(best q)

    const std::optional<cal::QSweepResult>& result() const { return result_; }
    QString resultText() const override;
    CalibrationChart* chart() const { return chart_; }
    ParamsPicker* paramsPicker() const { return params_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void processNoiseChosen(double q);

private:
    Job prepare() override;
    void clearResult() override;
    void onProgress(const cal::CalibrationProgress& p) override;
    void showSweep();
    void plot();

    QLabel* file_;
    QComboBox* filter_;
    ParamsPicker* params_;
    SystemChoice* system_;
    ui::NumberEdit *r_, *qMin_, *qMax_;
    QSpinBox* perDecade_;
    QPushButton* use_;
    CalibrationChart* chart_;
    QScatterSeries* live_ = nullptr;
    QList<QPointF> livePoints_;
    QString path_;
    std::shared_ptr<const Recording> rec_;
    std::optional<cal::QSweepResult> result_;
};

} // namespace sma::gui
