#include "app/gui/calibration/wire_fit_tab.h"
#include "app/gui/calibration/recording_batch.h"
#include "app/gui/recording_warnings.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>
#include <stdexcept>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/new_params_file.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/system_choice.h"
#include "app/gui/calibration/tab_layout.h"
#include "io/recording_reader.h"

namespace sma::gui {

namespace {

QString sci(double v) { return std::isfinite(v) ? QString::number(v, 'g', 4) : QStringLiteral("–"); }
QString modelText(ResistivityModel m) {
    return m == ResistivityModel::Mixture ? QObject::tr("mixture (3.43)") : QObject::tr("modified (6.35–6.36)");
}
} // namespace

WireFitTab::WireFitTab(QWidget* parent) : CalibrationJobTab(tr("fit cancelled: nothing was changed"), parent) {
    auto* open = new QPushButton(tr("Open recordings…"), this);
    open->setToolTip(tr("a full and a partial cycle of the same wire, with the laser (e.g. thesis-full and thesis-partial)"));
    files_ = new QLabel(tr("no recordings (each needs t_s, V_sma_V, R_meas_ohm and delta_meas_mm)"), this);
    files_->setWordWrap(true);
    params_ = new ParamsPicker(false, this);
    system_ = new SystemChoice(this);
    makeRunControls(tr("Run fit"), true, 4);
    table_ = new QTableWidget(0, 4, this);
    table_->setHorizontalHeaderLabels({tr("parameter"), tr("fitted"), tr("95 % interval"), tr("identified")});
    table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
    for (int c = 1; c < 4; ++c) table_->horizontalHeader()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
    table_->verticalHeader()->hide();
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
    table_->setMinimumHeight(table_->horizontalHeader()->sizeHint().height() + 6 * (table_->fontMetrics().height() + 6));
    apply_ = new QPushButton(tr("Apply to parameter set…"), this);
    setResultAction(apply_);
    apply_->setToolTip(tr("writes the fitted wire into a NEW parameter file: its \"uncertainty\" is what is still unknown"));
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    QVBoxLayout* c = makeControlsColumn(controls, open, files_);
    auto* form = new QFormLayout;
    form->addRow(tr("Parameter set"), params_);
    form->addRow(tr("System"), system_);
    c->addLayout(form);
    addRunControls(c);
    c->addWidget(summary_);
    c->addWidget(table_, 1);
    c->addWidget(apply_);
    c->addWidget(msg_);

    resistance_ = new CalibrationChart(tr("Resistance (first recording)"), tr("t (s)"), tr("R (Ω)"), false, false, this);
    displacement_ = new CalibrationChart(tr("Displacement (first recording)"), tr("t (s)"), tr("δ (mm)"), false, false, this);
    placeBesideControls(this, controls, 380, 500, stackPlots(this, resistance_, displacement_));

    connect(open, &QPushButton::clicked, this, [this] {
        const QString dir = paths_.isEmpty() ? calibrationStartFolder() : QFileInfo(paths_.front()).absolutePath();
        const QStringList files = QFileDialog::getOpenFileNames(this, tr("Recordings with the laser"), dir,
                                                                tr("Recordings (*.csv);;All files (*)"));
        if (!files.isEmpty()) openRecordings(files);
    });
    connect(apply_, &QPushButton::clicked, this, [this] {
        const QString out = askNewParamsFile(this, fitSpec_, QStringLiteral("wire-fitted.json"));
        if (!out.isEmpty()) applyTo(out);
    });
}

void WireFitTab::setSystem(SystemKind k) { system_->setSystem(k); }

bool WireFitTab::openRecordings(const QStringList& paths) {
    if (!readyForNewInput(tr("a %1 is running: cancel it before opening other recordings").arg(tr("fit")))) return false;
    inputs_.reset();
    result_.reset();
    table_->setRowCount(0);
    resistance_->clear();
    displacement_->clear();
    paths_ = paths;
    inputs_ = openRecordingBatch<cal::WireFitInput>(paths, files_, msg_, recMeta_,
                                                    [](Recording& rec) { return cal::wireFitInputFromRecording(rec); });
    if (!inputs_) return false;
    const auto& first = inputs_->front();
    resistance_->addLine(tr("measured"), decimatedPoints(first.t_s, first.R_meas_ohm), ui::colors::orange);
    displacement_->addLine(tr("measured"), decimatedPoints(first.t_s, first.delta_meas_mm), ui::colors::orange);
    resistance_->rescale();
    displacement_->rescale();
    msg_->showInfo(tr("%n recording(s); choose the set and Run fit", nullptr, int(inputs_->size())));
    return true;
}

CalibrationJobTab::Job WireFitTab::prepare() {
    if (!inputs_) throw std::invalid_argument(tr("open recordings with t_s, V_sma_V, R_meas_ohm and delta_meas_mm first").toStdString());
    cal::WireFitOptions o;
    o.system = system_->system(&recMeta_);
    fitParams_ = params_->load();
    fitSpec_ = params_->spec();
    auto in = inputs_;
    auto out = std::make_shared<cal::WireFitResult>();
    const MaterialParams p = fitParams_;
    return {[in, out, p, o](const cal::CalibrationControl& control) { *out = cal::fitWire(*in, p, o, control); },
            [this, out] {
                result_ = *out;
                showFit();
            },
            tr("fitting the wire (%1 rig) from %2, both resistance models…").arg(QString::fromLatin1(toString(o.system)), fitSpec_)};
}

void WireFitTab::clearResult() {
    result_.reset();
    table_->setRowCount(0);
}

void WireFitTab::onProgress(const cal::CalibrationProgress& p) {
    stage_->setText(tr("pass %1 of %2 · iteration %3 · %4 model runs · cost %5")
                        .arg(p.stage)
                        .arg(p.stages)
                        .arg(p.step)
                        .arg(p.evaluations)
                        .arg(sci(p.objective)));
}

void WireFitTab::showFit() {
    stage_->setText(tr("%1 iterations · %2 model runs · %3 s")
                        .arg(result_->chosen.iterations)
                        .arg(result_->chosen.runs)
                        .arg(result_->seconds, 0, 'f', 1));
    plotOverlay();
    showParameters();
    apply_->setEnabled(true);
    msg_->showInfo(result_->notIdentified.empty()
                       ? tr("every parameter identified; Apply writes a new parameter file")
                       : tr("not identified from these records: %1 (kept at the set's value with its spread); "
                            "Apply writes a new parameter file")
                             .arg(QString::fromStdString([&] {
                                 std::string s;
                                 for (const auto& k : result_->notIdentified) s += (s.empty() ? "" : ", ") + k;
                                 return s;
                             }())));
}

QString WireFitTab::resultText() const {
    if (!result_) return {};
    const auto& f = result_->chosen;
    return tr("resistance model %1%2\nR rmse %3 → %4 Ω · displacement rmse %5 → %6 mm\nnoise: R %7 Ω, laser %8 mm")
        .arg(modelText(f.model),
             result_->modelDecided ? tr(" (evidence margin %1)").arg(result_->logEvidenceMargin, 0, 'f', 0)
                                   : tr(" (undecided: the set's kept)"))
        .arg(f.rmseR_before_ohm, 0, 'f', 4)
        .arg(f.rmseR_after_ohm, 0, 'f', 4)
        .arg(f.rmseDelta_before_mm, 0, 'f', 4)
        .arg(f.rmseDelta_after_mm, 0, 'f', 4)
        .arg(sci(f.sR_ohm), sci(f.sDelta_mm));
}

void WireFitTab::plotOverlay() {
    resistance_->clear();
    displacement_->clear();
    if (!result_) return;
    const auto& o = result_->overlay;
    resistance_->addLine(tr("measured"), decimatedPoints(o.t_s, o.R_meas), ui::colors::orange);
    resistance_->addLine(tr("model before"), decimatedPoints(o.t_s, o.R_before), ui::colors::black, Qt::DashLine);
    resistance_->addLine(tr("model after"), decimatedPoints(o.t_s, o.R_after), ui::colors::blue);
    displacement_->addLine(tr("measured"), decimatedPoints(o.t_s, o.delta_meas), ui::colors::orange);
    displacement_->addLine(tr("model before"), decimatedPoints(o.t_s, o.delta_before), ui::colors::black, Qt::DashLine);
    displacement_->addLine(tr("model after"), decimatedPoints(o.t_s, o.delta_after), ui::colors::blue);
    resistance_->rescale();
    displacement_->rescale();
}

void WireFitTab::showParameters() {
    table_->setRowCount(0);
    if (!result_) return;
    for (const auto& w : result_->chosen.params) {
        const int row = table_->rowCount();
        table_->insertRow(row);
        table_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(w.key)));
        table_->setItem(row, 1, new QTableWidgetItem(sci(w.fitted)));
        table_->setItem(row, 2, new QTableWidgetItem(QStringLiteral("[%1, %2]").arg(sci(w.lo95), sci(w.hi95))));
        table_->setItem(row, 3, new QTableWidgetItem(w.fixed ? tr("fixed") : w.identified ? tr("yes") : tr("no (prior)")));
    }
}

QString WireFitTab::applyTo(const QString& outPath) {
    if (!result_) {
        msg_->showError(tr("nothing to apply: run the fit first"));
        return msg_->text();
    }
    std::vector<std::string> from;
    for (const QString& p : paths_) from.push_back(p.toStdString());
    const QString err = writeNewParamsShown(
        msg_, [&] { return cal::applyWireFit(fitParams_, *result_, from); }, outPath, fitSpec_,
        tr("written %1 (fit recorded under \"calibration\")").arg(outPath));
    if (err.isEmpty()) emit parameterFileWritten(outPath);
    return err;
}

void WireFitTab::setAppearance(const ui::PlotAppearance& a) {
    resistance_->setAppearance(a);
    displacement_->setAppearance(a);
}

} // namespace sma::gui
