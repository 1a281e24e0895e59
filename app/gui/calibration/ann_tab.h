#pragma once
// The networks of thesis 6.3 (`calibrate ann`, docs/calibration.md "ANN"): one or more recordings
// with the laser, ANN-I on a base filter's estimates or ANN-II on the measurements, the base
// filter's set; cal::trainAnn (Levenberg-Marquardt, 15 % held out for early stopping) runs on a
// worker thread with a progress bar and Cancel, the validation curve (train and held-out RMSE per
// epoch) drawn live; then the net against the laser on the first recording. "Save and use as
// filter…" writes the net's JSON and offers it as the filter "ann:<file>" to the filter panel
// (live runs) and the offline analysis; "Use a saved net…" does the same for an existing file.
#include <QStringList>

#include <memory>
#include <optional>
#include <vector>

#include "app/gui/calibration/calibration_job_tab.h"
#include "calibration/ann_training.h"
#include "widgets/plot/plot_palette.h"

class QComboBox;
class QLabel;
class QLineSeries;
class QPushButton;
class QSpinBox;

namespace sma::gui {

class CalibrationChart;
class ParamsPicker;
class SystemChoice;

class AnnTab : public CalibrationJobTab {
    Q_OBJECT
public:
    explicit AnnTab(QWidget* parent = nullptr);

    bool openRecordings(const QStringList& paths);  // false: the message names the file and what is missing
    void setKind(est::AnnKind k);
    void setBaseFilter(const QString& name);
    // Writes the trained net to path and emits annFilterChosen("ann:" + path); error text or empty.
    QString saveTo(const QString& path);
    QString useSaved(const QString& path);  // checks the file, then emits annFilterChosen

    const std::optional<cal::AnnTrainingResult>& result() const { return result_; }
    CalibrationChart* curveChart() const { return curve_; }
    CalibrationChart* overlayChart() const { return overlay_; }
    QString resultText() const override;
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void annFilterChosen(const QString& filterName);

private:
    // The training's result and, on the first recording, the net's and the base filter's
    // displacement next to the laser (filled on the worker).
    struct Outcome {
        cal::AnnTrainingResult result;
        std::vector<double> t, laser, base, net;
    };

    Job prepare() override;
    void clearResult() override;
    void onProgress(const cal::CalibrationProgress& p) override;
    void onCancelled() override;
    void showTraining(const Outcome& o);
    void plotResult();

    QLabel* files_;
    QComboBox *kind_, *base_;
    QSpinBox* seed_;
    ParamsPicker* params_;
    SystemChoice* system_;
    QPushButton* save_;
    CalibrationChart *curve_, *overlay_;
    QLineSeries* liveCurve_ = nullptr;
    QList<QPointF> livePoints_;
    QStringList paths_;
    std::shared_ptr<const std::vector<cal::AnnTrainingInput>> inputs_;
    Recording recMeta_;
    std::optional<cal::AnnTrainingResult> result_;
    std::vector<double> plotT_, plotLaser_, plotBase_, plotNet_;
    cal::AnnTrainingOptions trained_;  // the options of the result
    int maxEpochs_ = 1000;
};

} // namespace sma::gui
