#pragma once
// Offline analysis: open a recording (or a folder of them), rerun one or several filters on
// it against any parameter set (progress, cancel), and see which filter follows the wire: the
// overlay of every filter's displacement with its ±2σ band over the measured (and true) one,
// each filter's error over time, and a metrics table (RMSE, max error, 1σ/2σ coverage, mean
// NIS, cost per step) computed by core's runEstimator - the same numbers `smasense-cli
// estimate` prints for the same --params. "Run all" analyses every recording of the folder,
// one table row per recording and filter; a recording that cannot be read is named and
// skipped. The Columns tab plots any recorded column against time or another column.
#include <QWidget>

#include <memory>
#include <vector>

#include "app/session/offline_analysis.h"
#include "widgets/plot/plot_palette.h"

class QCheckBox;
class QComboBox;
class QHBoxLayout;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QTabWidget;

namespace sma::ui {
class TimeSeriesPlot;
} // namespace sma::ui

namespace sma::gui {

class AnalysisPlots;
class ColumnPlotter;
class ParamsPicker;

class AnalysisPanel : public QWidget {
    Q_OBJECT
public:
    explicit AnalysisPanel(QWidget* parent = nullptr);
    ~AnalysisPanel() override;

    void openRecording(const QString& path);
    // Every recording (*.csv) in dir and its subfolders (a session folder holds one folder per
    // run); false when there is none.
    bool openFolder(const QString& dir);
    QStringList recordings() const { return paths_; }
    QString currentRecording() const;
    void setFilters(const QStringList& names);
    // The filters' parameter set: a builtin name or file; empty: the recording's own set.
    void setParamsSpec(const QString& spec);
    QString paramsSpec() const;
    // What --system, --q and --r of the command line set (the parameter set: setParamsSpec).
    void setOverrides(const app::AnalysisOverrides& o) { extra_ = o; }
    void setStartFolder(const QString& dir) { startDir_ = dir; }
    // Adds a filter that is not built in ("ann:<net.json>"), checked.
    void addFilter(const QString& name);
    void run();    // the current recording
    void runAll(); // every recording of the list, one after the other
    void cancel();
    bool isRunning() const;
    QTableWidget* metricsTable() const { return table_; }
    const std::vector<app::AnalysisResultPtr>& results() const { return results_; }
    ui::TimeSeriesPlot* overlay() const;
    ui::TimeSeriesPlot* errorPlot() const;
    AnalysisPlots* plots() const { return plots_; }
    ColumnPlotter* columnPlotter() const { return columns_; }
    void setAppearance(const ui::PlotAppearance& a);
    // On the frame clock: the visible plots redraw what changed (after a resize, at the new width).
    void refreshPlots();

signals:
    void finished(bool cancelled, QString error); // a run (or a Run all) ended
    void message(QString text);

private:
    void connectSignals(QPushButton* open, QPushButton* openDir);
    void select(int index);
    void start(const std::vector<QString>& queue);
    void runNext();
    void onLoaded(const app::RecordingPtr& rec, const QString& settings);
    void onResult(const app::AnalysisResultPtr& r);
    void onFinished(bool cancelled, const QString& error);
    void addRow(const QString& filter, const QStringList& cells, const QString& recording);
    QString label(const QString& path) const;
    void showError(const QString& error);

    app::OfflineAnalysis analysis_;
    QStringList paths_;
    QString folder_, startDir_;
    QComboBox* which_;
    QLabel *file_, *settings_;
    // What settings_ shows for the current recording: its text, the reader's warnings and the
    // model-adequacy warnings of the filters run on it so far (each once, named by filter).
    QString settingsText_;
    std::vector<std::string> recordingWarnings_, modelWarnings_;
    ParamsPicker* params_;
    std::vector<QCheckBox*> filters_;
    QHBoxLayout* filterRow_ = nullptr;
    QPushButton *run_, *runAll_, *cancel_;
    QProgressBar* progress_;
    QTabWidget* tabs_;
    AnalysisPlots* plots_;
    ColumnPlotter* columns_;
    QTableWidget* table_;
    std::vector<app::AnalysisResultPtr> results_;
    app::AnalysisOverrides extra_, extraRun_;
    std::vector<std::string> names_;  // the filters of the run in progress
    std::vector<QString> queue_;      // recordings still to analyse
    QString running_;                 // the recording being analysed ("" while idle)
    int batchSize_ = 0, batchDone_ = 0;
    bool loadOnly_ = false, pendingRun_ = false, batchCancelled_ = false;
    QStringList batchErrors_;
    ui::PlotAppearance look_;
};

} // namespace sma::gui
