#include "app/gui/calibration/heat_fit_tab.h"
#include "app/gui/recording_warnings.h"

#include <QComboBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineSeries>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>
#include <stdexcept>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/new_params_file.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/tab_layout.h"
#include "app/gui/calibration/system_choice.h"
#include "io/recording_reader.h"

namespace sma::gui {

namespace {
constexpr int kRedrawMs = 100;                   // live objective: at most 10 redraws a second

QString sci(double v) { return std::isfinite(v) ? QString::number(v, 'g', 4) : QStringLiteral("–"); }

// coefficient / start / fitted, read-only, tall enough for the beam rig's six without a scroll bar.
QTableWidget* makeCoefficientTable(QWidget* parent) {
    auto* t = new QTableWidget(0, 3, parent);
    t->setHorizontalHeaderLabels({QObject::tr("coefficient"), QObject::tr("start"), QObject::tr("fitted")});
    t->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
    t->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
    t->horizontalHeader()->setSectionResizeMode(2, QHeaderView::ResizeToContents);
    t->verticalHeader()->hide();
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
    t->verticalHeader()->setDefaultSectionSize(t->fontMetrics().height() + 8);
    t->setFixedHeight(t->horizontalHeader()->sizeHint().height() + 6 * (t->fontMetrics().height() + 8) + 4);
    return t;
}
} // namespace

HeatFitTab::HeatFitTab(QWidget* parent) : CalibrationJobTab(tr("fit cancelled: nothing was changed"), parent) {
    auto* open = new QPushButton(tr("Open recording…"), this);
    file_ = new QLabel(tr("no recording (needs t_s, V_sma_V and delta_meas_mm)"), this);
    file_->setWordWrap(true);
    params_ = new ParamsPicker(false, this);
    system_ = new SystemChoice(this);
    start_ = new QComboBox(this);
    start_->addItem(tr("auto (by rig)"), int(cal::HeatFitStart::Auto));
    start_->setItemData(0, tr("spring: the parameter set's h; beam: the Table 4.1 initial values, as the thesis did"),
                        Qt::ToolTipRole);
    start_->addItem(tr("the parameter set"), int(cal::HeatFitStart::ParameterSet));
    start_->addItem(tr("Table 4.1 initial values"), int(cal::HeatFitStart::ThesisTable41Initial));
    start_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    start_->setMinimumContentsLength(18);
    makeRunControls(tr("Run fit"), true, 4);
    coeffs_ = makeCoefficientTable(this);
    apply_ = new QPushButton(tr("Apply to parameter set…"), this);
    setResultAction(apply_);
    apply_->setToolTip(tr("writes the fitted convection into a NEW parameter file, with the fit recorded in it"));
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    QVBoxLayout* c = makeControlsColumn(controls, open, file_);
    auto* form = new QFormLayout;
    form->addRow(tr("Parameter set"), params_);
    form->addRow(tr("System"), system_);
    form->addRow(tr("Start from"), start_);
    c->addLayout(form);
    addRunControls(c);
    c->addWidget(summary_);
    c->addWidget(coeffs_);
    c->addWidget(apply_);
    c->addWidget(msg_);
    c->addStretch(1);

    objective_ = new CalibrationChart(tr("Objective 4.4 per iteration"), tr("iteration"), tr("f (mm)"), false, true, this);
    overlay_ = new CalibrationChart(tr("Open-loop displacement"), tr("t (s)"), tr("δ (mm)"), false, false, this);
    QSplitter* plots = stackPlots(this, objective_, overlay_);
    plots->setStretchFactor(0, 2);
    plots->setStretchFactor(1, 3);
    placeBesideControls(this, controls, 360, 460, plots);

    onOpenFile(open, this, tr("Recording with measured displacement"), tr("Recordings (*.csv);;All files (*)"), &path_,
               [this](const QString& p) { openRecording(p); });
    connect(apply_, &QPushButton::clicked, this, [this] {
        const QString out = askNewParamsFile(this, fitSpec_, QStringLiteral("heat-fitted.json"));
        if (!out.isEmpty()) applyTo(out);
    });
}

void HeatFitTab::setSystem(SystemKind k) { system_->setSystem(k); }

bool HeatFitTab::openRecording(const QString& path) {
    if (!readyForNewInput(tr("a %1 is running: cancel it before opening another recording").arg(tr("fit")))) return false;
    path_ = path;
    file_->setText(path);
    input_.reset();
    result_.reset();
    coeffs_->setRowCount(0);
    objective_->clear();
    overlay_->clear();
    try {
        Recording rec = readRecording(path.toStdString());
        showWithWarnings(file_, path, rec.warnings);
        input_ = std::make_shared<cal::HeatFitInput>(cal::heatFitInputFromRecording(rec));
        rec.data.clear();
        recMeta_ = std::move(rec);
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        return false;
    }
    overlay_->addLine(tr("measured"), decimatedPoints(input_->t_s, input_->delta_meas_mm), ui::colors::orange);
    overlay_->rescale();
    msg_->showInfo(tr("%1 samples, %2 s; choose the set and Run fit")
                       .arg(input_->t_s.size())
                       .arg(input_->t_s.empty() ? 0.0 : input_->t_s.back() - input_->t_s.front(), 0, 'f', 1));
    return true;
}

CalibrationJobTab::Job HeatFitTab::prepare() {
    if (!input_) throw std::invalid_argument(tr("open a recording with t_s, V_sma_V and delta_meas_mm first").toStdString());
    cal::HeatFitOptions o;
    o.system = system_->system(&recMeta_);
    o.start = static_cast<cal::HeatFitStart>(start_->currentData().toInt());
    fitParams_ = params_->load();
    fitSpec_ = params_->spec();
    auto in = input_;
    auto out = std::make_shared<cal::HeatFitResult>();
    const MaterialParams p = fitParams_;
    return {[in, out, p, o](const cal::CalibrationControl& control) { *out = cal::fitHeatTransfer(*in, p, o, control); },
            [this, out] {
                result_ = *out;
                showFit();
            },
            tr("fitting the %1 rig's convection from %2…").arg(QString::fromLatin1(toString(o.system)), fitSpec_)};
}

void HeatFitTab::clearResult() {
    result_.reset();
    coeffs_->setRowCount(0);
    objective_->clear();
    livePoints_.clear();
    liveObjective_ = objective_->addLine(tr("best f of the stage"), {}, ui::colors::blue);
    sinceRedraw_.start();
}

void HeatFitTab::onProgress(const cal::CalibrationProgress& p) {
    stage_->setText(tr("stage %1 of %2 · iteration %3 · %4 model runs · f %5 mm")
                        .arg(p.stage)
                        .arg(p.stages)
                        .arg(p.step)
                        .arg(p.evaluations)
                        .arg(p.objective, 0, 'f', 4));
    if (!std::isfinite(p.objective) || !liveObjective_) return;
    livePoints_ << QPointF(p.step, p.objective);
    if (sinceRedraw_.elapsed() < kRedrawMs) return;
    sinceRedraw_.restart();
    objective_->setPoints(liveObjective_, livePoints_);
    objective_->rescale();
}

void HeatFitTab::onCancelled() {
    if (!liveObjective_) return;
    objective_->setPoints(liveObjective_, livePoints_);
    objective_->rescale();
}

void HeatFitTab::showFit() {
    const auto& r = *result_;
    stage_->setText(tr("%1 stages · %2 iterations · %3 model runs · %4 s · %5")
                        .arg(r.stages)
                        .arg(r.iterations)
                        .arg(r.evaluations)
                        .arg(r.seconds, 0, 'f', 1)
                        .arg(QString::fromStdString(r.stopReason)));
    objective_->clear();
    liveObjective_ = nullptr;
    QList<QPointF> hist;
    for (std::size_t i = 0; i < r.objectiveHistory.size(); ++i) hist << QPointF(double(i), r.objectiveHistory[i]);
    objective_->addLine(tr("best f of the stage (stages: 5 ms, 2.5 ms, 1 ms sub-steps)"), hist, ui::colors::blue);
    objective_->rescale();
    plotOverlay();
    showCoefficients();
    apply_->setEnabled(true);
    msg_->showInfo(tr("max error %1 → %2 mm; Apply writes a new parameter file")
                       .arg(r.max_err_before_mm, 0, 'f', 4)
                       .arg(r.max_err_after_mm, 0, 'f', 4));
}

QString HeatFitTab::resultText() const {
    if (!result_) return {};
    const auto& r = *result_;
    return tr("max error %1 → %2 mm\nRMSE %3 → %4 mm\nobjective 4.4 %5 → %6 mm (%7 measured samples)")
        .arg(r.max_err_before_mm, 0, 'f', 4)
        .arg(r.max_err_after_mm, 0, 'f', 4)
        .arg(r.rmse_before_mm, 0, 'f', 4)
        .arg(r.rmse_after_mm, 0, 'f', 4)
        .arg(r.objective_before_mm, 0, 'f', 3)
        .arg(r.objective_after_mm, 0, 'f', 3)
        .arg(r.measured);
}

void HeatFitTab::plotOverlay() {
    overlay_->clear();
    if (!result_) return;
    const auto& r = *result_;
    overlay_->addLine(tr("measured"), decimatedPoints(r.t_s, r.delta_meas_mm), ui::colors::orange);
    overlay_->addLine(tr("model before"), decimatedPoints(r.t_s, r.delta_before_mm), ui::colors::black, Qt::DashLine);
    overlay_->addLine(tr("model after"), decimatedPoints(r.t_s, r.delta_after_mm), ui::colors::blue);
    overlay_->rescale();
}

void HeatFitTab::showCoefficients() {
    coeffs_->setRowCount(0);
    if (!result_) return;
    for (const auto& k : result_->coefficients) {
        const int row = coeffs_->rowCount();
        coeffs_->insertRow(row);
        coeffs_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(k.key) + (k.fixed ? tr(" (fixed)") : QString())));
        coeffs_->setItem(row, 1, new QTableWidgetItem(sci(k.start)));
        coeffs_->setItem(row, 2, new QTableWidgetItem(sci(k.fitted)));
    }
}

QString HeatFitTab::applyTo(const QString& outPath) {
    if (!result_) {
        msg_->showError(tr("nothing to apply: run the fit first"));
        return msg_->text();
    }
    const QString err = writeNewParamsShown(
        msg_, [this] { return cal::applyHeatFit(fitParams_, *result_, path_.toStdString()); }, outPath, fitSpec_,
        tr("written %1 (%2; fit recorded under \"calibration\")")
            .arg(outPath, result_->system == SystemKind::Beam ? tr("beam.convection") : tr("thermal.convection")));
    if (err.isEmpty()) emit parameterFileWritten(outPath);
    return err;
}

void HeatFitTab::setAppearance(const ui::PlotAppearance& a) {
    objective_->setAppearance(a);
    overlay_->setAppearance(a);
}

} // namespace sma::gui
