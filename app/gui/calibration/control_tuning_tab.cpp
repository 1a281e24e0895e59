#include "app/gui/calibration/control_tuning_tab.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QScatterSeries>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "app/gui/calibration/calibration_chart.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/system_choice.h"
#include "app/gui/calibration/tab_layout.h"
#include "control/control_gains.h"

namespace sma::gui {

ControlTuningTab::ControlTuningTab(QWidget* parent) : CalibrationJobTab(tr("tuning cancelled"), parent) {
    params_ = new ParamsPicker(false, this);
    system_ = new SystemChoice(this);
    system_->setSystem(SystemKind::Spring);
    feedback_ = new QComboBox(this);
    feedback_->addItems({QStringLiteral("selfsense"), QStringLiteral("laser")});
    feedback_->setToolTip(tr("the feedback the gains are for (the beam needs its own: docs/control.md)"));
    cost_ = new QComboBox(this);
    cost_->addItem(tr("steps: the matched wire"), QStringLiteral("steps"));
    cost_->addItem(tr("targets: every target wire, steps and sine"), QStringLiteral("targets"));
    cost_->setToolTip(tr("steps: setpoint-steps on the matched wire, seeds 1-2, reported on 11-13; targets: "
                         "every control-targets wire (matched, h, Cv, +5 °C, Ks off the set), setpoint-steps and "
                         "setpoint-sine-0.05Hz, seed 21, reported on 22-25 (as calibrate control --cost)"));
    evaluations_ = new QSpinBox(this);
    evaluations_->setRange(4, 2000);
    evaluations_->setValue(60);
    evaluations_->setToolTip(tr("most closed-loop runs of the search (each on seeds 1 and 2)"));
    makeRunControls(tr("Tune gains"), false, 6);
    save_ = new QPushButton(tr("Save gains file…"), this);
    setResultAction(save_);
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    auto* intro = new QLabel(tr("Nelder–Mead over Kp, Ki, Kd on the simulated rig, by the chosen cost: the "
                                "setpoint-steps profile on the matched wire (seeds 1–2, reported on 11–13), or every "
                                "target wire on steps and sine (seed 21, reported on 22–25)."), this);
    intro->setWordWrap(true);
    QVBoxLayout* c = makeControlsColumn(controls, intro, new QWidget(this));
    auto* form = new QFormLayout;
    form->addRow(tr("Parameter set"), params_);
    form->addRow(tr("System"), system_);
    form->addRow(tr("Feedback"), feedback_);
    form->addRow(tr("Cost"), cost_);
    form->addRow(tr("Runs at most"), evaluations_);
    c->addLayout(form);
    addRunControls(c);
    c->addWidget(summary_);
    c->addWidget(save_);
    c->addWidget(msg_);
    c->addStretch(1);
    chart_ = new CalibrationChart(tr("Step-response cost of each closed-loop run"), tr("run"), tr("cost (mm²)"), false,
                                  true, this);
    placeBesideControls(this, controls, 340, 440, chart_);

    connect(save_, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Gains file"), calibrationStartFolder() + "/gains.json",
                                                          tr("Gains (*.json)"));
        if (path.isEmpty()) return;
        if (const QString e = saveTo(path); !e.isEmpty()) msg_->showError(e);
    });
}

void ControlTuningTab::setEvaluations(int n) { evaluations_->setValue(n); }
void ControlTuningTab::setCost(const QString& cost) { cost_->setCurrentIndex(std::max(0, cost_->findData(cost))); }

ctrl::GainTuningOptions ControlTuningTab::options() const {
    return cost_->currentData().toString() == QLatin1String("targets") ? ctrl::GainTuningOptions::targets()
                                                                       : ctrl::GainTuningOptions{};
}

CalibrationJobTab::Job ControlTuningTab::prepare() {
    std::string label;
    const MaterialParams p = params_->load(nullptr, &label);
    const SystemKind system = system_->system(nullptr);
    ctrl::GainTuningOptions o = options();
    o.feedback = feedback_->currentText() == QLatin1String("laser") ? ctrl::Feedback::Laser : ctrl::Feedback::Estimate;
    o.maxEvaluations = evaluations_->value();
    auto out = std::make_shared<ctrl::GainTuningResult>();
    return {[p, system, o, out](const cal::CalibrationControl& control) {
                *out = ctrl::tuneGains(p, system, o, [&control, &o](int n, double cost) {
                    control.throwIfCancelled();  // between closed-loop runs
                    cal::CalibrationProgress pr;
                    pr.evaluations = n;
                    pr.objective = cost;
                    pr.fraction = std::min(1.0, double(n) / double(o.maxEvaluations));
                    control.report(pr);
                });
            },
            [this, out] {
                result_ = *out;
                save_->setEnabled(true);
                msg_->showInfo(tr("%1 closed-loop runs; save the gains for the Control tab").arg(result_->evaluations));
            },
            tr("tuning on %1, %2, feedback %3, cost %4…")
                .arg(QString::fromStdString(label), QString::fromLatin1(toString(system)), feedback_->currentText(),
                     cost_->currentData().toString())};
}

void ControlTuningTab::clearResult() {
    livePoints_.clear();
    chart_->clear();
    live_ = chart_->addPoints(tr("runs"), {}, ui::colors::blue, 7);
    result_.reset();
}

void ControlTuningTab::onProgress(const cal::CalibrationProgress& p) {
    if (!std::isfinite(p.objective) || !live_) return;
    livePoints_ << QPointF(p.evaluations, p.objective);
    chart_->setPoints(live_, livePoints_);
    chart_->rescale();
}

QString ControlTuningTab::resultText() const {
    if (!result_) return {};
    const auto& r = *result_;
    QString s = tr("Kp %1 V/mm, Ki %2 V/(mm s), Kd %3 V s/mm\n")
                    .arg(r.gains.Kp_V_per_mm, 0, 'g', 4)
                    .arg(r.gains.Ki_V_per_mm_s, 0, 'g', 4)
                    .arg(r.gains.Kd_V_s_per_mm, 0, 'g', 4);
    for (const ctrl::TuningReportRow& row : ctrl::reportRows(r)) {
        const QString what = QString::fromStdString(row.label);
        if (!row.steps) {  // a sine: no overshoot or settling
            s += tr("%1: rms %2 mm\n").arg(what).arg(row.figures.rms_mm, 0, 'f', 4);
            continue;
        }
        s += tr("%1: rms %2, overshoot %3 mm, settle %4 s\n")
                 .arg(what)
                 .arg(row.figures.rms_mm, 0, 'f', 4)
                 .arg(row.figures.overshoot_mm, 0, 'f', 4)
                 .arg(row.figures.settle_s, 0, 'f', 2);
    }
    return s.trimmed();
}

QString ControlTuningTab::saveTo(const QString& path) {
    if (!result_) return tr("tune the gains first");
    try {
        ctrl::saveGains(path.toStdString(), result_->gains);
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
    msg_->showInfo(tr("gains written to %1: load them in the Control tab").arg(path));
    emit gainsFileWritten(path);
    return {};
}

void ControlTuningTab::setAppearance(const ui::PlotAppearance& a) { chart_->setAppearance(a); }

} // namespace sma::gui
