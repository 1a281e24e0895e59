#include "app/gui/analysis_panel.h"
#include "app/gui/recording_warnings.h"

#include <QCheckBox>
#include <QColor>
#include <QComboBox>
#include <QDir>
#include <QDirIterator>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

#include "app/gui/analysis_plots.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/column_plotter.h"
#include "widgets/plot/time_series_plot.h"

namespace sma::gui {

namespace {
QString cell(double v, int decimals) { return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–"); }

// Table columns; "recording" last, so a single recording's table reads as before.
enum Col { Filter, Rmse, MaxErr, RmseTrue, Cover1True, Cover2True, Cover2Meas, Nis, UsPerStep, Steps, Diverged, Rec, NCols };
} // namespace

AnalysisPanel::AnalysisPanel(QWidget* parent) : QWidget(parent) {
    auto* open = new QPushButton(tr("Open recording…"), this);
    auto* openDir = new QPushButton(tr("Open folder…"), this);
    openDir->setToolTip(tr("Every recording (*.csv) in a folder and its subfolders: pick one, or Run all"));
    which_ = new QComboBox(this);
    which_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    which_->setMinimumContentsLength(24);
    file_ = new QLabel(tr("no recording"), this);
    file_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    settings_ = new QLabel(this);
    settings_->setStyleSheet(QStringLiteral("color: gray"));
    settings_->setWordWrap(true);
    params_ = new ParamsPicker(true, this);
    params_->setToolTip(tr("The filters' parameter set: the recording's own, a builtin or a file (as estimate --params)"));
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
                                      : tr("particle filter over h, Cv, ΔT, Rs and Ks (2048 wires; about 1 ms of CPU per sample)"));
        filters_.push_back(c);
        filterRow->addWidget(c);
    }
    filterRow_ = filterRow;
    filterRow->addStretch();
    run_ = new QPushButton(tr("Run"), this);
    runAll_ = new QPushButton(tr("Run all"), this);
    runAll_->setToolTip(tr("Analyse every recording of the folder: one table row per recording and filter"));
    runAll_->setEnabled(false);
    cancel_ = new QPushButton(tr("Cancel"), this);
    cancel_->setEnabled(false);
    progress_ = new QProgressBar(this);
    progress_->setRange(0, 1000);

    auto* top = new QGridLayout;
    top->addWidget(open, 0, 0);
    top->addWidget(openDir, 0, 1);
    top->addWidget(which_, 0, 2);
    top->addWidget(file_, 0, 3, 1, 2);
    top->addWidget(new QLabel(tr("Parameter set"), this), 1, 0);
    top->addWidget(params_, 1, 1, 1, 2);
    top->addWidget(settings_, 1, 3, 1, 2);
    top->addLayout(filterRow, 2, 0, 1, 5);
    top->addWidget(run_, 3, 0);
    top->addWidget(runAll_, 3, 1);
    top->addWidget(cancel_, 3, 2);
    top->addWidget(progress_, 3, 3, 1, 2);
    top->setColumnStretch(4, 1);

    table_ = new QTableWidget(0, NCols, this);
    table_->setHorizontalHeaderLabels({tr("filter"), tr("RMSE (mm)"), tr("max error (mm)"), tr("RMSE truth (mm)"),
                                       tr("truth in ±1σ"), tr("truth in ±2σ"), tr("meas. in ±2σ"), tr("mean NIS"),
                                       tr("µs/step"), tr("steps"), tr("diverged"), tr("recording")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setMinimumHeight(120);
    plots_ = new AnalysisPlots(this);
    plots_->setMinimumSize(360, 240);
    // Plots and metrics side by side: the plots get most of the width, the table the rest.
    auto* split = new QSplitter(Qt::Horizontal, this);
    split->addWidget(plots_);
    split->addWidget(table_);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 2);
    split->setSizes({650, 350}); // in proportion: the table scrolls sideways, the plots need the width
    columns_ = new ColumnPlotter(this);
    tabs_ = new QTabWidget(this);
    tabs_->addTab(split, tr("Filters"));
    tabs_->addTab(columns_, tr("Columns"));
    auto* lay = new QVBoxLayout(this);
    lay->addLayout(top);
    lay->addWidget(tabs_, 1);
    connectSignals(open, openDir);
}

void AnalysisPanel::connectSignals(QPushButton* open, QPushButton* openDir) {
    connect(open, &QPushButton::clicked, this, [this] {
        const QString start = currentRecording().isEmpty() ? startDir_ : QFileInfo(currentRecording()).absolutePath();
        const QString p = QFileDialog::getOpenFileName(this, tr("Recording to analyse"), start, tr("Recordings (*.csv)"));
        if (!p.isEmpty()) openRecording(p);
    });
    connect(openDir, &QPushButton::clicked, this, [this] {
        const QString d = QFileDialog::getExistingDirectory(this, tr("Folder of recordings"), folder_.isEmpty() ? startDir_ : folder_);
        if (!d.isEmpty() && !openFolder(d)) emit message(tr("%1: no recording (*.csv) in it").arg(d));
    });
    connect(which_, &QComboBox::currentIndexChanged, this, &AnalysisPanel::select);
    connect(run_, &QPushButton::clicked, this, &AnalysisPanel::run);
    connect(runAll_, &QPushButton::clicked, this, &AnalysisPanel::runAll);
    connect(cancel_, &QPushButton::clicked, this, &AnalysisPanel::cancel);
    connect(columns_, &ColumnPlotter::message, this, &AnalysisPanel::message);
    connect(&analysis_, &app::OfflineAnalysis::loaded, this, &AnalysisPanel::onLoaded);
    connect(&analysis_, &app::OfflineAnalysis::resultReady, this, &AnalysisPanel::onResult);
    connect(&analysis_, &app::OfflineAnalysis::progress, this, [this](int i, int n, double f) {
        const double one = (i + f) / std::max(1, n);
        progress_->setValue(int((batchDone_ + one) / std::max(1, batchSize_) * 1000));
    });
    connect(&analysis_, &app::OfflineAnalysis::finished, this, &AnalysisPanel::onFinished);
}

AnalysisPanel::~AnalysisPanel() { analysis_.cancel(); }

ui::TimeSeriesPlot* AnalysisPanel::overlay() const { return plots_->overlay(); }
ui::TimeSeriesPlot* AnalysisPanel::errorPlot() const { return plots_->errorPlot(); }

void AnalysisPanel::refreshPlots() {
    if (!isVisible()) return;
    if (plots_->isVisible()) plots_->refresh();
    columns_->refresh();
}

void AnalysisPanel::setAppearance(const ui::PlotAppearance& a) {
    look_ = a;
    plots_->setAppearance(a);
    columns_->setAppearance(a);
}

QString AnalysisPanel::label(const QString& path) const {
    return folder_.isEmpty() ? QFileInfo(path).fileName() : QDir(folder_).relativeFilePath(path);
}

QString AnalysisPanel::currentRecording() const {
    const int i = which_->currentIndex();
    return i >= 0 && i < paths_.size() ? paths_[i] : QString();
}

void AnalysisPanel::openRecording(const QString& path) {
    folder_.clear();
    paths_ = {path};
    runAll_->setEnabled(false);
    const QSignalBlocker b(which_);
    which_->clear();
    which_->addItem(QFileInfo(path).fileName());
    which_->setVisible(false);
    select(0);
}

bool AnalysisPanel::openFolder(const QString& dir) {
    QStringList found;
    QDirIterator it(dir, {QStringLiteral("*.csv")}, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) found << it.next();
    if (found.isEmpty()) return false;
    found.sort();
    folder_ = dir;
    paths_ = found;
    {
        const QSignalBlocker b(which_);
        which_->clear();
        for (const QString& p : found) which_->addItem(label(p));
        which_->setVisible(true);
    }
    runAll_->setEnabled(true);
    select(0);
    return true;
}

void AnalysisPanel::select(int index) {
    if (index < 0 || index >= paths_.size()) return;
    const QString path = paths_[index];
    file_->setText(path);
    settings_->clear();
    plots_->reset();
    columns_->setRecording(0, nullptr, QString());
    // Read it at once (off the GUI thread) so its columns can be plotted before any filter runs.
    if (analysis_.isRunning()) return; // a run is in progress: it is read when analysed
    loadOnly_ = true;
    running_ = path;
    analysis_.run(path, {});
}

void AnalysisPanel::setFilters(const QStringList& names) {
    for (auto* c : filters_) c->setChecked(names.contains(c->text()));
}

void AnalysisPanel::setParamsSpec(const QString& spec) { params_->setSpec(spec); }
QString AnalysisPanel::paramsSpec() const { return params_->spec(); }

bool AnalysisPanel::isRunning() const { return !running_.isEmpty() && !loadOnly_; }

void AnalysisPanel::run() {
    if (currentRecording().isEmpty()) return;
    start({currentRecording()});
}

void AnalysisPanel::runAll() {
    start(std::vector<QString>(paths_.begin(), paths_.end()));
}

void AnalysisPanel::start(const std::vector<QString>& queue) {
    if (isRunning() || queue.empty()) return;
    if (loadOnly_ && !running_.isEmpty()) { // still reading the recording: run when it is read
        pendingRun_ = true;
        queue_ = queue;
        return;
    }
    names_.clear();
    for (auto* c : filters_)
        if (c->isChecked()) names_.push_back(c->text().toStdString());
    if (names_.empty()) {
        emit message(tr("choose at least one filter"));
        return;
    }
    app::AnalysisOverrides o = extra_;
    if (const QString spec = params_->spec(); !spec.isEmpty()) {
        try {
            o.params = params_->load(nullptr, &o.paramsLabel);
        } catch (const std::exception& e) {
            showError(tr("parameter set: %1").arg(QString::fromStdString(e.what())));
            emit finished(false, tr("parameter set: %1").arg(QString::fromStdString(e.what())));
            return;
        }
    }
    extraRun_ = o;
    queue_ = queue;
    results_.clear();
    table_->setRowCount(0);
    batchSize_ = int(queue.size());
    batchDone_ = 0;
    batchCancelled_ = false;
    batchErrors_.clear();
    progress_->setValue(0);
    run_->setEnabled(false);
    runAll_->setEnabled(false);
    cancel_->setEnabled(true);
    runNext();
}

void AnalysisPanel::runNext() {
    running_ = queue_.front();
    queue_.erase(queue_.begin());
    loadOnly_ = false;
    analysis_.run(running_, names_, extraRun_);
}

void AnalysisPanel::cancel() {
    batchCancelled_ = true;
    queue_.clear();
    analysis_.cancel();
}

void AnalysisPanel::showError(const QString& error) {
    // In the panel, not only in the status bar: the file stays named but is marked unusable.
    QString shown;
    for (QChar ch : error) shown += ch.isPrint() || ch == QLatin1Char('\n') ? ch : QChar(0xfffd);
    if (shown.size() > 400) shown = shown.left(400) + QStringLiteral("…");
    settings_->setText(QStringLiteral("<span style='color:#d55e00'>%1</span>").arg(shown.toHtmlEscaped()));
    emit message(shown);
}

void AnalysisPanel::onLoaded(const app::RecordingPtr& rec, const QString& settings) {
    if (running_ != currentRecording()) return; // a batch's other recordings: their rows only
    settingsText_ = tr("%1 samples · %2").arg(rec->rows()).arg(settings);
    recordingWarnings_ = rec->warnings;
    modelWarnings_.clear();
    showWithWarnings(settings_, settingsText_, recordingWarnings_);
    plots_->showRecording(rec);
    columns_->setRecording(0, rec, QFileInfo(running_).fileName());
}

void AnalysisPanel::addRow(const QString& filter, const QStringList& cells, const QString& recording) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    table_->setItem(row, Filter, new QTableWidgetItem(filter));
    for (int c = 0; c < cells.size(); ++c) table_->setItem(row, Rmse + c, new QTableWidgetItem(cells[c]));
    table_->setItem(row, Rec, new QTableWidgetItem(recording));
}

void AnalysisPanel::onResult(const app::AnalysisResultPtr& r) {
    const auto& m = r->metrics;
    QStringList cells{cell(m.rmse_mm, 4),        cell(m.max_err_mm, 4),       cell(m.rmse_true_mm, 4),
                      cell(m.cover1sigma_true, 3), cell(m.cover2sigma_true, 3), cell(m.cover2sigma_meas, 3),
                      cell(m.mean_nis, 3),       cell(m.us_per_step, 2),      QString::number(m.steps),
                      m.diverged ? tr("at %1 s").arg(m.diverged_at_s, 0, 'f', 2) : tr("no")};
    if (!r->error.empty()) cells[0] = QString::fromStdString(r->error);
    addRow(QString::fromStdString(r->filter), cells, label(running_));
    if (!m.warnings.empty()) {
        // The model does not fit this record (estimate's `warnings`): marked on the filter's row,
        // the warnings in its tooltip, and listed under the recording while it is shown.
        QStringList lines;
        for (const auto& w : m.warnings) lines << QString::fromStdString(w);
        QTableWidgetItem* item = table_->item(table_->rowCount() - 1, Filter);
        item->setText(QStringLiteral("⚠ ") + item->text());
        item->setForeground(QColor(0xd5, 0x5e, 0x00));
        item->setToolTip(lines.join(QLatin1Char('\n')));
        if (running_ == currentRecording()) {
            for (const auto& w : m.warnings) modelWarnings_.push_back(r->filter + ": " + w);
            std::vector<std::string> all = recordingWarnings_;
            all.insert(all.end(), modelWarnings_.begin(), modelWarnings_.end());
            // A few lines under the file, the rest on the rows: the plots keep their room.
            constexpr std::size_t kShown = 3;
            if (all.size() > kShown) {
                const std::size_t more = all.size() - (kShown - 1);
                all.resize(kShown - 1);
                all.push_back(tr("%1 more: hover a ⚠ row of the table").arg(more).toStdString());
            }
            showWithWarnings(settings_, settingsText_, all);
        }
        emit message(tr("%1: %2").arg(QString::fromStdString(r->filter), lines.first()));
    }
    if (running_ == currentRecording()) {
        results_.push_back(r);
        plots_->addResult(r);
        return;
    }
    // Another recording of a batch: its metrics stay, its trajectory is not kept.
    auto slim = std::make_shared<app::AnalysisResult>();
    slim->filter = r->filter;
    slim->metrics = r->metrics;
    slim->error = r->error;
    results_.push_back(slim);
}

void AnalysisPanel::onFinished(bool cancelled, const QString& error) {
    const QString done = running_;
    const bool wasLoad = loadOnly_;
    running_.clear();
    loadOnly_ = false;
    if (wasLoad) { // the recording was read for its columns
        if (!error.isEmpty() && done == currentRecording()) showError(error);
        if (pendingRun_) {
            pendingRun_ = false;
            start(std::vector<QString>(queue_));
        } else if (done != currentRecording()) {
            select(which_->currentIndex()); // another one was chosen while this one was read
        }
        return;
    }
    ++batchDone_;
    if (!error.isEmpty()) { // named and skipped; the rest of the batch goes on
        batchErrors_ << tr("%1: %2").arg(label(done), error);
        addRow(tr("(skipped)"), {error.left(200)}, label(done));
        if (done == currentRecording()) showError(error);
    }
    if (!cancelled && !batchCancelled_ && !queue_.empty()) {
        runNext();
        return;
    }
    run_->setEnabled(true);
    runAll_->setEnabled(paths_.size() > 1);
    cancel_->setEnabled(false);
    const bool stopped = cancelled || batchCancelled_;
    if (stopped) emit message(tr("analysis cancelled"));
    else progress_->setValue(1000);
    if (batchSize_ > 1 && !batchErrors_.isEmpty())
        emit message(tr("%1 of %2 recordings skipped: %3").arg(batchErrors_.size()).arg(batchSize_).arg(batchErrors_.join(QStringLiteral("; "))));
    plots_->refresh();
    emit finished(stopped, batchErrors_.join(QStringLiteral("\n")));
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
