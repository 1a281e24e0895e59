#pragma once
// Process-noise sweep (thesis 4.3.3b, 4.4.3, Figs. 4.11c-d): runs the chosen filter over a
// recording with measured displacement for each q of a log grid (cal::sweepQ, both cores) on a
// worker thread, with progress and Cancel; RMSE vs q on log axes, the best q marked.
// "Use in the filter" emits processNoiseChosen(best q) for the filter panel.
#include <QWidget>

#include <memory>
#include <optional>

#include "calibration/q_sweep.h"
#include "io/recording_data.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QLineSeries;
class QProgressBar;
class QPushButton;
class QScatterSeries;
class QSpinBox;

namespace sma::ui {
class NumberEdit;
}

namespace sma::gui {

class CalibrationChart;
class CalibrationRunner;
class ParamsPicker;
class StatusMessage;
class SystemChoice;

class QSweepTab : public QWidget {
    Q_OBJECT
public:
    explicit QSweepTab(QWidget* parent = nullptr);
    ~QSweepTab() override;

    bool openRecording(const QString& path);
    void setFilter(const QString& name);
    void setGrid(double qMin, double qMax, int perDecade);
    bool run();  // starts the sweep; false (with the message) if it cannot
    void cancel();
    bool isRunning() const;
    void useBestQ();  // emits processNoiseChosen(best q)

    const std::optional<cal::QSweepResult>& result() const { return result_; }
    QString resultText() const;
    StatusMessage* message() const { return msg_; }
    QProgressBar* progressBar() const { return progress_; }
    CalibrationChart* chart() const { return chart_; }
    ParamsPicker* paramsPicker() const { return params_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void processNoiseChosen(double q);
    void finished(bool cancelled, const QString& error);

private:
    void onProgress(const cal::CalibrationProgress& p);
    void onFinished(bool cancelled, const QString& error);
    void plot();

    QLabel *file_, *summary_;
    QComboBox* filter_;
    ParamsPicker* params_;
    SystemChoice* system_;
    ui::NumberEdit *r_, *qMin_, *qMax_;
    QSpinBox* perDecade_;
    QPushButton *run_, *cancel_, *use_;
    QProgressBar* progress_;
    StatusMessage* msg_;
    CalibrationChart* chart_;
    QScatterSeries* live_ = nullptr;
    QList<QPointF> livePoints_;
    CalibrationRunner* runner_;
    QString path_;
    std::shared_ptr<const Recording> rec_;
    std::shared_ptr<cal::QSweepResult> pending_;
    std::optional<cal::QSweepResult> result_;
};

} // namespace sma::gui
