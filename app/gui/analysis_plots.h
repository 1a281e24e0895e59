#pragma once
// The offline analysis's two time views, one above the other on one time axis: each filter's
// displacement with its ±2σ band over the measured (and, for a simulation, the true) one, and
// each filter's error over time against the reference the metrics use first - the truth when
// the recording has it, else the measured displacement - with its ±2σ band (where the band
// covers 0, the reference is inside the filter's 2σ). One colour per filter, the same in both.
#include <QWidget>

#include <memory>
#include <utility>
#include <vector>

#include "app/session/offline_analysis.h"
#include "widgets/plot/plot_palette.h"

namespace sma::ui {
class SampleTable;
class TimeSeriesPlot;
} // namespace sma::ui

namespace sma::gui {

class AnalysisPlots : public QWidget {
    Q_OBJECT
public:
    explicit AnalysisPlots(QWidget* parent = nullptr);
    ~AnalysisPlots() override;

    void reset();                                        // no recording, no filters
    void showRecording(const app::RecordingPtr& rec);    // measured (and true) displacement
    void addResult(const app::AnalysisResultPtr& r);      // one filter: its estimate, band and error
    void setAppearance(const ui::PlotAppearance& a);
    void refresh();

    ui::TimeSeriesPlot* overlay() const { return overlay_; }
    ui::TimeSeriesPlot* errorPlot() const { return error_; }
    // Palette index and pen style of the i-th filter (distinct for the first 12).
    static std::pair<int, Qt::PenStyle> filterStyle(int i);

private:
    void rebuild();

    ui::TimeSeriesPlot* overlay_ = nullptr;
    ui::TimeSeriesPlot* error_ = nullptr;
    std::vector<std::unique_ptr<ui::SampleTable>> tables_;
    app::RecordingPtr rec_;
    int filters_ = 0;
    bool againstTruth_ = false;
    ui::PlotAppearance look_;
};

} // namespace sma::gui
