#pragma once
// Offline analysis: open a recording, rerun one or several filters on it (progress,
// cancel), overlay their displacement against the measured one, and a metrics table
// (RMSE, max error, mean NIS, cost per step) computed by core's runEstimator - the same
// numbers `smasense-cli estimate` prints.
#include <QWidget>

#include <memory>
#include <vector>

#include "app/session/offline_analysis.h"
#include "widgets/plot/plot_palette.h"

class QCheckBox;
class QHBoxLayout;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QVBoxLayout;

namespace sma::ui {
class SampleTable;
class TimeSeriesPlot;
} // namespace sma::ui

namespace sma::gui {

class AnalysisPanel : public QWidget {
    Q_OBJECT
public:
    explicit AnalysisPanel(QWidget* parent = nullptr);
    ~AnalysisPanel() override;

    void openRecording(const QString& path);
    void setFilters(const QStringList& names);
    // Adds a filter that is not built in ("ann:<net.json>"), checked.
    void addFilter(const QString& name);
    void run();
    void cancel();
    bool isRunning() const;
    QTableWidget* metricsTable() const { return table_; }
    const std::vector<app::AnalysisResultPtr>& results() const { return results_; }
    ui::TimeSeriesPlot* overlay() const { return plot_; }
    void setAppearance(const ui::PlotAppearance& a);

signals:
    void finished(bool cancelled, QString error);
    void message(QString text);

private:
    void onLoaded(const app::RecordingPtr& rec, const QString& settings);
    void onResult(const app::AnalysisResultPtr& r);
    void resetPlot();

    app::OfflineAnalysis analysis_;
    QString path_;
    QLabel *file_, *settings_;
    std::vector<QCheckBox*> filters_;
    QHBoxLayout* filterRow_ = nullptr;
    QPushButton *run_, *cancel_;
    QProgressBar* progress_;
    QVBoxLayout* plotHost_;
    ui::TimeSeriesPlot* plot_ = nullptr;
    std::vector<std::unique_ptr<ui::SampleTable>> tables_;
    QTableWidget* table_;
    std::vector<app::AnalysisResultPtr> results_;
    ui::PlotAppearance look_;
};

} // namespace sma::gui
