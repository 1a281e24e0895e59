#include "app/gui/analysis_plots.h"

#include <QAreaSeries>
#include <QLegendMarker>
#include <QSplitter>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "widgets/plot/sample_table.h"
#include "widgets/plot/time_series_plot.h"

namespace sma::gui {

namespace {
namespace c = ui::colors;
// Orange is the measured displacement and black the truth: the filters take the other six,
// vermillion (the one nearest orange) not before the fourth.
constexpr int kFilterColors[] = {c::blue, c::green, c::purple, c::vermillion, c::skyBlue, c::yellow};
} // namespace

std::pair<int, Qt::PenStyle> AnalysisPlots::filterStyle(int i) {
    const int n = int(std::size(kFilterColors));
    static const Qt::PenStyle styles[] = {Qt::SolidLine, Qt::DashLine, Qt::DashDotLine};
    return {kFilterColors[i % n], styles[(i / n) % 3]};
}

AnalysisPlots::AnalysisPlots(QWidget* parent) : QWidget(parent) {
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(0, 0, 0, 0);
    rebuild();
}

AnalysisPlots::~AnalysisPlots() = default;

void AnalysisPlots::rebuild() {
    // New plots for a new run: TimeSeriesPlot has no "remove series", and a fresh chart is cheap.
    delete findChild<QSplitter*>(QString(), Qt::FindDirectChildrenOnly);
    overlay_ = error_ = nullptr;
    tables_.clear();
    auto* split = new QSplitter(Qt::Vertical, this);
    overlay_ = new ui::TimeSeriesPlot(tr("Offline: displacement (±2σ bands)"), tr("δ (mm)"), QString(), split);
    error_ = new ui::TimeSeriesPlot(againstTruth_ ? tr("Error against the truth (±2σ)") : tr("Error against the measured δ (±2σ)"),
                                    tr("δ̂ − δ (mm)"), QString(), split);
    for (ui::TimeSeriesPlot* p : {overlay_, error_}) {
        p->setTimeWindow(0);
        p->setAppearance(look_);
        p->setMinimumHeight(140);
        split->addWidget(p);
    }
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 2);
    // One time axis: zooming or panning one view moves the other.
    connect(overlay_, &ui::TimeSeriesPlot::viewRangeChanged, error_, &ui::TimeSeriesPlot::setViewRange);
    connect(error_, &ui::TimeSeriesPlot::viewRangeChanged, overlay_, &ui::TimeSeriesPlot::setViewRange);
    layout()->addWidget(split);
    filters_ = 0;
}

void AnalysisPlots::reset() {
    rec_.reset();
    againstTruth_ = false;
    rebuild();
}

void AnalysisPlots::showRecording(const app::RecordingPtr& rec) {
    rec_ = rec;
    const auto* time = rec->column("t_s");
    const auto* meas = rec->column("delta_meas_mm");
    const auto* truth = rec->column("delta_true_mm");
    againstTruth_ = truth != nullptr;
    rebuild();
    // Offline: every sample at full resolution (the recording is in memory anyway).
    auto t = std::make_unique<ui::SampleTable>(std::vector<std::string>{"delta_meas_mm", "delta_true_mm"},
                                               ui::Retention::keepAll());
    for (std::size_t i = 0; time && i < rec->rows(); ++i) {
        const double v[] = {meas ? (*meas)[i] : NAN, truth ? (*truth)[i] : NAN};
        t->append((*time)[i], v);
    }
    if (meas) overlay_->addSeries({tr("δ measured"), t.get(), 0, c::orange});
    if (truth) overlay_->addSeries({tr("δ true"), t.get(), 1, c::black, ui::AxisSide::Left, Qt::DotLine});
    tables_.push_back(std::move(t));
    overlay_->refresh();
}

void AnalysisPlots::addResult(const app::AnalysisResultPtr& r) {
    if (r->t.empty()) return;
    const auto* time = rec_ ? rec_->column("t_s") : nullptr;
    const auto* ref = rec_ ? rec_->column(againstTruth_ ? "delta_true_mm" : "delta_meas_mm") : nullptr;
    auto t = std::make_unique<ui::SampleTable>(std::vector<std::string>{"delta", "sd", "err"}, ui::Retention::keepAll());
    std::size_t j = 0; // the recording's row at the estimate's time (both in time order)
    for (std::size_t i = 0; i < r->t.size(); ++i) {
        double err = NAN;
        if (time && ref) {
            while (j + 1 < time->size() && (*time)[j] < r->t[i]) ++j;
            if (j < time->size() && (*time)[j] == r->t[i]) err = r->delta[i] - (*ref)[j];
        }
        const double v[] = {r->delta[i], r->sd[i], err};
        t->append(r->t[i], v);
    }
    const auto [color, style] = filterStyle(filters_++);
    const QString name = QString::fromStdString(r->filter);
    overlay_->addBand({name + tr(" ±2σ"), t.get(), 0, 1, 2.0, color});
    overlay_->addSeries({name, t.get(), 0, color, ui::AxisSide::Left, style});
    // The bands stay out of the overlay's legend (it is the crowded one); the error view lists them.
    for (QLegendMarker* m : overlay_->chart()->legend()->markers())
        if (qobject_cast<QAreaSeries*>(m->series())) m->setVisible(false);
    error_->addBand({name + tr(" ±2σ"), t.get(), 2, 1, 2.0, color});
    error_->addSeries({name, t.get(), 2, color, ui::AxisSide::Left, style});
    tables_.push_back(std::move(t));
    refresh();
}

void AnalysisPlots::setAppearance(const ui::PlotAppearance& a) {
    look_ = a;
    overlay_->setAppearance(a);
    error_->setAppearance(a);
}

void AnalysisPlots::refresh() {
    overlay_->refresh();
    error_->refresh();
}

} // namespace sma::gui
