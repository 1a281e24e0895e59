#include "app/gui/analysis_panel.h"
#include "app/gui/recording_warnings.h"

#include <QCheckBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

#include "widgets/plot/sample_table.h"
#include "widgets/plot/time_series_plot.h"

namespace sma::gui {

namespace {
QString cell(double v, int decimals) { return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–"); }
} // namespace

AnalysisPanel::AnalysisPanel(QWidget* parent) : QWidget(parent) {
    auto* open = new QPushButton(tr("Open recording…"), this);
    file_ = new QLabel(tr("no recording"), this);
    settings_ = new QLabel(this);
    settings_->setStyleSheet(QStringLiteral("color: gray"));
    settings_->setWordWrap(true);
    auto* filterRow = new QHBoxLayout;
    for (const auto& n : est::estimatorNames()) {
        auto* c = new QCheckBox(QString::fromStdString(n), this);
        c->setChecked(n == "selfsense" || n == "openloop");
        filters_.push_back(c);
        filterRow->addWidget(c);
    }
    for (const auto& n : est::offlineEstimatorNames()) {  // the smoother and the particle filter
        auto* c = new QCheckBox(QString::fromStdString(n), this);
        c->setToolTip(n == "smoother" ? tr("RTS smoother of selfsense: every estimate uses the whole record")
                                      : tr("particle filter over h, Cv, ΔT, Rs and Ks (1024 wires; about 3 ms per sample)"));
        filters_.push_back(c);
        filterRow->addWidget(c);
    }
    filterRow_ = filterRow;
    filterRow->addStretch();
    run_ = new QPushButton(tr("Run"), this);
    cancel_ = new QPushButton(tr("Cancel"), this);
    cancel_->setEnabled(false);
    progress_ = new QProgressBar(this);
    progress_->setRange(0, 1000);
    table_ = new QTableWidget(0, 10, this);
    table_->setHorizontalHeaderLabels({tr("filter"), tr("RMSE (mm)"), tr("max error (mm)"), tr("RMSE truth (mm)"),
                                       tr("truth in ±1σ"), tr("truth in ±2σ"), tr("mean NIS"), tr("µs/step"), tr("steps"), tr("diverged")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);

    auto* top = new QGridLayout;
    top->addWidget(open, 0, 0);
    top->addWidget(file_, 0, 1, 1, 3);
    top->addWidget(settings_, 1, 1, 1, 3);
    top->addLayout(filterRow, 2, 0, 1, 4);
    top->addWidget(run_, 3, 0);
    top->addWidget(cancel_, 3, 1);
    top->addWidget(progress_, 3, 2, 1, 2);
    // Plot and metrics side by side: the table is narrow and needs the height for all seven filters.
    auto* split = new QSplitter(Qt::Horizontal, this);
    auto* plotBox = new QWidget(split);
    plotHost_ = new QVBoxLayout(plotBox);
    plotHost_->setContentsMargins(0, 0, 0, 0);
    split->addWidget(plotBox);
    split->addWidget(table_);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 2);
    plotBox->setMinimumHeight(200);
    plotBox->setMinimumWidth(400);
    table_->setMinimumHeight(150);
    auto* lay = new QVBoxLayout(this);
    lay->addLayout(top);
    lay->addWidget(split, 1);
    resetPlot();

    connect(open, &QPushButton::clicked, this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Recording to analyse"), path_, tr("Recordings (*.csv)"));
        if (!p.isEmpty()) openRecording(p);
    });
    connect(run_, &QPushButton::clicked, this, &AnalysisPanel::run);
    connect(cancel_, &QPushButton::clicked, this, &AnalysisPanel::cancel);
    connect(&analysis_, &app::OfflineAnalysis::loaded, this, &AnalysisPanel::onLoaded);
    connect(&analysis_, &app::OfflineAnalysis::resultReady, this, &AnalysisPanel::onResult);
    connect(&analysis_, &app::OfflineAnalysis::progress, this, [this](int i, int n, double f) {
        progress_->setValue(int((i + f) / std::max(1, n) * 1000));
    });
    connect(&analysis_, &app::OfflineAnalysis::finished, this, [this](bool cancelled, const QString& error) {
        run_->setEnabled(true);
        cancel_->setEnabled(false);
        if (!error.isEmpty()) {
            // In the panel, not only in the status bar: the file stays named but is marked unusable.
            QString shown;
            for (QChar ch : error) shown += ch.isPrint() || ch == QLatin1Char('\n') ? ch : QChar(0xfffd);
            if (shown.size() > 400) shown = shown.left(400) + QStringLiteral("…");
            settings_->setText(QStringLiteral("<span style='color:#d55e00'>%1</span>").arg(shown.toHtmlEscaped()));
            emit message(shown);
        }
        else if (cancelled) emit message(tr("analysis cancelled"));
        else progress_->setValue(1000);
        if (plot_) plot_->refresh();
        emit finished(cancelled, error);
    });
}

AnalysisPanel::~AnalysisPanel() { analysis_.cancel(); }

void AnalysisPanel::setAppearance(const ui::PlotAppearance& a) {
    look_ = a;
    if (plot_) plot_->setAppearance(a);
}

void AnalysisPanel::resetPlot() {
    delete plot_;
    tables_.clear();
    plot_ = new ui::TimeSeriesPlot(tr("Offline: displacement"), tr("δ (mm)"), QString(), this);
    plot_->setTimeWindow(0);
    plot_->setAppearance(look_);
    plotHost_->addWidget(plot_);
}

void AnalysisPanel::openRecording(const QString& path) {
    path_ = path;
    file_->setText(path);
    settings_->clear();
}

void AnalysisPanel::setFilters(const QStringList& names) {
    for (auto* c : filters_) c->setChecked(names.contains(c->text()));
}

bool AnalysisPanel::isRunning() const { return analysis_.isRunning(); }

void AnalysisPanel::run() {
    if (path_.isEmpty() || analysis_.isRunning()) return;
    std::vector<std::string> names;
    for (auto* c : filters_)
        if (c->isChecked()) names.push_back(c->text().toStdString());
    if (names.empty()) {
        emit message(tr("choose at least one filter"));
        return;
    }
    results_.clear();
    table_->setRowCount(0);
    resetPlot();
    progress_->setValue(0);
    run_->setEnabled(false);
    cancel_->setEnabled(true);
    analysis_.run(path_, names);
}

void AnalysisPanel::cancel() { analysis_.cancel(); }

void AnalysisPanel::onLoaded(const app::RecordingPtr& rec, const QString& settings) {
    showWithWarnings(settings_, tr("%1 samples · %2").arg(rec->rows()).arg(settings), rec->warnings);
    // Offline: every sample at full resolution (the recording is in memory anyway).
    auto t = std::make_unique<ui::SampleTable>(std::vector<std::string>{"delta_meas_mm", "delta_true_mm"},
                                               ui::Retention::keepAll());
    const auto* time = rec->column("t_s");
    const auto* meas = rec->column("delta_meas_mm");
    const auto* truth = rec->column("delta_true_mm");
    for (std::size_t i = 0; time && i < rec->rows(); ++i) {
        const double v[] = {meas ? (*meas)[i] : NAN, truth ? (*truth)[i] : NAN};
        t->append((*time)[i], v);
    }
    plot_->addSeries({tr("δ measured"), t.get(), 0, ui::colors::orange});
    if (truth) plot_->addSeries({tr("δ true"), t.get(), 1, ui::colors::black, ui::AxisSide::Left, Qt::DotLine});
    tables_.push_back(std::move(t));
    plot_->refresh();
}

void AnalysisPanel::onResult(const app::AnalysisResultPtr& r) {
    results_.push_back(r);
    const int row = table_->rowCount();
    table_->insertRow(row);
    const auto& m = r->metrics;
    const QStringList cells{QString::fromStdString(r->filter), cell(m.rmse_mm, 4), cell(m.max_err_mm, 4),
                            cell(m.rmse_true_mm, 4), cell(m.cover1sigma_true, 3), cell(m.cover2sigma_true, 3),
                            cell(m.mean_nis, 3), cell(m.us_per_step, 2),
                            QString::number(m.steps),
                            m.diverged ? tr("at %1 s").arg(m.diverged_at_s, 0, 'f', 2) : tr("no")};
    for (int c = 0; c < cells.size(); ++c) table_->setItem(row, c, new QTableWidgetItem(cells[c]));
    if (!r->error.empty()) table_->setItem(row, 1, new QTableWidgetItem(QString::fromStdString(r->error)));
    if (r->t.empty()) return;
    auto t = std::make_unique<ui::SampleTable>(std::vector<std::string>{"delta", "sd"}, ui::Retention::keepAll());
    for (std::size_t i = 0; i < r->t.size(); ++i) {
        const double v[] = {r->delta[i], r->sd[i]};
        t->append(r->t[i], v);
    }
    namespace c = ui::colors;
    static const int palette[] = {c::blue, c::vermillion, c::green, c::purple, c::skyBlue, c::black, c::yellow};
    const int color = palette[(results_.size() - 1) % 7];
    plot_->addSeries({QString::fromStdString(r->filter), t.get(), 0, color});
    tables_.push_back(std::move(t));
    plot_->refresh();
}

void AnalysisPanel::addFilter(const QString& name) {
    for (auto* c : filters_)
        if (c->text() == name) {
            c->setChecked(true);
            return;
        }
    auto* c = new QCheckBox(name, this);
    c->setChecked(true);
    filters_.push_back(c);
    filterRow_->insertWidget(filterRow_->count() - 1, c);  // before the stretch
}

} // namespace sma::gui
