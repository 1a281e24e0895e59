#include "app/gui/control_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include <cmath>

#include "control/setpoint_profile.h"
#include "widgets/plot/time_series_plot.h"

namespace sma::gui {

namespace {
QDoubleSpinBox* gainBox(QWidget* parent, double max, const QString& suffix) {
    auto* b = new QDoubleSpinBox(parent);
    b->setDecimals(3);
    b->setRange(0.0, max);
    b->setSingleStep(0.1);
    b->setSuffix(suffix);
    return b;
}
} // namespace

ControlPanel::ControlPanel(const ui::SampleTable* estimates, int estimateDeltaColumn, QWidget* parent)
    : QWidget(parent), table_({"delta_ref_mm", "delta_meas_mm", "u_ctrl_V"}) {
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(buildForm());
    plot_ = new ui::TimeSeriesPlot(tr("Displacement control"), tr("displacement (mm)"), tr("u_ctrl (V)"), this);
    plot_->addSeries({tr("δ_ref set-point"), &table_, 0, 0, ui::AxisSide::Left, Qt::DashLine});
    if (estimates) plot_->addSeries({tr("δ estimated"), estimates, estimateDeltaColumn, 1, ui::AxisSide::Left});
    plot_->addSeries({tr("δ laser"), &table_, 1, 2, ui::AxisSide::Left});
    plot_->addSeries({tr("u_ctrl"), &table_, 2, 3, ui::AxisSide::Right});
    plot_->setTimeWindow(60.0);
    plot_->setMinimumHeight(260);
    layout->addWidget(plot_, 1);
    setChoice(app::ControlChoice{});
}

QWidget* ControlPanel::buildForm() {
    auto* w = new QWidget(this);
    auto* form = new QFormLayout(w);
    enabled_ = new QCheckBox(tr("Control the displacement (instead of playing the waveform)"), w);
    form->addRow(enabled_);
    setpoint_ = new QComboBox(w);
    setpoint_->setEditable(true);
    for (const auto& n : ctrl::builtinSetpointNames()) setpoint_->addItem(QString::fromStdString(n));
    auto* browse = new QPushButton(tr("File…"), w);
    connect(browse, &QPushButton::clicked, this, &ControlPanel::chooseSetpointFile);
    auto* sp = new QHBoxLayout;
    sp->addWidget(setpoint_, 1);
    sp->addWidget(browse);
    form->addRow(tr("Set-point"), sp);
    feedback_ = new QComboBox(w);
    for (const auto& n : app::feedbackNames()) feedback_->addItem(QString::fromStdString(n));
    form->addRow(tr("Feedback"), feedback_);
    kp_ = gainBox(w, 100, tr(" V/mm"));
    ki_ = gainBox(w, 100, tr(" V/(mm s)"));
    kd_ = gainBox(w, 100, tr(" V s/mm"));
    rate_ = gainBox(w, 1000, tr(" mm/s"));
    feedForward_ = gainBox(w, 1, QString());
    feedForward_->setSingleStep(0.05);
    feedForward_->setToolTip(tr("0..1: weight of the steady-state inverse u_ff(δ_ref) (0: feedback alone)"));
    feedForward_->setObjectName(QStringLiteral("feedForward"));
    blend_ = gainBox(w, 50, tr(" mm"));
    blend_->setObjectName(QStringLiteral("branchBlend_mm"));
    blend_->setToolTip(tr("travel of the set-point over which the feed-forward moves to the other hysteresis branch "
                          "after a reversal (0: at once; the beam's gains file uses 0.5 mm; docs/control.md)"));
    adapt_ = gainBox(w, 1, QString());
    adapt_->setSingleStep(0.1);
    adapt_->setObjectName(QStringLiteral("feedForwardAdapt"));
    adapt_->setToolTip(tr("0..1: how much of the heat loss and transformation shift the filter has learned the "
                          "feed-forward uses (0: the parameter set's steady state; the spring's gains file uses 1; "
                          "docs/control.md, \"Adaptive feed-forward\")"));
    holdAfter_ = gainBox(w, 1000, tr(" s"));
    holdAfter_->setObjectName(QStringLiteral("holdAfter_s"));
    holdAfter_->setToolTip(tr("with an estimate as feedback, hold the voltage once the set-point has stood this long "
                              "and the estimate is on it (0: never; the spring's gains file uses 2 s; docs/control.md, "
                              "\"Holding a level\")"));
    holdEnter_ = gainBox(w, 1000, tr(" mm"));
    holdEnter_->setSingleStep(0.01);
    holdEnter_->setObjectName(QStringLiteral("holdEnter_mm"));
    holdEnter_->setToolTip(tr("the hold starts only with the estimate's 1 s mean this close to the set-point"));
    holdBand_ = gainBox(w, 100, tr(" sd"));
    holdBand_->setObjectName(QStringLiteral("holdBand_sd"));
    holdBand_->setToolTip(tr("the hold ends when the estimate's 1 s mean leaves the set-point by this many of its sd"));
    form->addRow(tr("Kp"), kp_);
    form->addRow(tr("Ki"), ki_);
    form->addRow(tr("Kd"), kd_);
    form->addRow(tr("Set-point rate limit"), rate_);
    form->addRow(tr("Feed-forward weight"), feedForward_);
    form->addRow(tr("Branch blend"), blend_);
    form->addRow(tr("Learned-wire feed-forward"), adapt_);
    form->addRow(tr("Hold a level after"), holdAfter_);
    form->addRow(tr("Hold from within"), holdEnter_);
    form->addRow(tr("Hold while within"), holdBand_);
    gainsFile_ = new QLabel(w);
    auto* load = new QPushButton(tr("Load gains…"), w);
    connect(load, &QPushButton::clicked, this, &ControlPanel::loadGainsFile);
    auto* gf = new QHBoxLayout;
    gf->addWidget(gainsFile_, 1);
    gf->addWidget(load);
    form->addRow(tr("Gains file"), gf);
    start_ = new QPushButton(tr("Start control"), w);
    start_->setToolTip(tr("Starts a run with closed-loop control (Run ▸ Start does the same when the box above is ticked)"));
    connect(start_, &QPushButton::clicked, this, [this] {
        enabled_->setChecked(true);
        emit startRequested();
    });
    form->addRow(start_);
    return w;
}

ctrl::ControlGains ControlPanel::gains() const {
    ctrl::ControlGains g = base_;
    g.Kp_V_per_mm = kp_->value();
    g.Ki_V_per_mm_s = ki_->value();
    g.Kd_V_s_per_mm = kd_->value();
    g.referenceRate_mm_per_s = rate_->value();
    g.feedForward = feedForward_->value();
    g.branchBlend_mm = blend_->value();
    g.feedForwardAdapt = adapt_->value();
    g.holdAfter_s = holdAfter_->value();
    g.holdEnter_mm = holdEnter_->value();
    g.holdBand_sd = holdBand_->value();
    return g;
}

std::optional<app::ControlChoice> ControlPanel::choice(QString* error) const {
    app::ControlChoice c;
    if (!enabled_->isChecked()) return c;
    c.enabled = true;
    c.setpointSpec = setpoint_->currentText().trimmed().toStdString();
    try {
        c.setpoint = ctrl::loadSetpoint(c.setpointSpec);
    } catch (const std::exception& e) {
        if (error) *error = tr("control set-point: %1").arg(QString::fromStdString(e.what()));
        return std::nullopt;
    }
    c.feedback = feedback_->currentText().toStdString();
    c.gains = gains();
    c.gainsFile = gainsPath_.toStdString();
    return c;
}

void ControlPanel::setChoice(const app::ControlChoice& c) {
    enabled_->setChecked(c.enabled);
    if (!c.setpointSpec.empty()) setpoint_->setCurrentText(QString::fromStdString(c.setpointSpec));
    feedback_->setCurrentText(QString::fromStdString(c.feedback));
    showGains(c.gains);
    gainsPath_ = QString::fromStdString(c.gainsFile);
    gainsFile_->setText(gainsPath_.isEmpty() ? tr("(built-in gains)") : QFileInfo(gainsPath_).fileName());
}

void ControlPanel::showGains(const ctrl::ControlGains& g) {
    base_ = g;  // the fields the form does not show (derivative filter, health limits) come from here
    kp_->setValue(g.Kp_V_per_mm);
    ki_->setValue(g.Ki_V_per_mm_s);
    kd_->setValue(g.Kd_V_s_per_mm);
    rate_->setValue(g.referenceRate_mm_per_s);
    feedForward_->setValue(g.feedForward);
    blend_->setValue(g.branchBlend_mm);
    adapt_->setValue(g.feedForwardAdapt);
    holdAfter_->setValue(g.holdAfter_s);
    holdEnter_->setValue(g.holdEnter_mm);
    holdBand_->setValue(g.holdBand_sd);
}

void ControlPanel::loadGainsFile() {
    const QString p = QFileDialog::getOpenFileName(this, tr("Gains file"), QString(), tr("Gains (*.json)"));
    if (p.isEmpty()) return;
    ctrl::ControlGains g;
    try {
        g = ctrl::loadGains(p.toStdString());
    } catch (const std::exception& e) {
        gainsFile_->setText(tr("error: %1").arg(QString::fromStdString(e.what())));
        return;
    }
    showGains(g);
    gainsPath_ = p;
    gainsFile_->setText(QFileInfo(p).fileName());
}

void ControlPanel::chooseSetpointFile() {
    const QString p = QFileDialog::getOpenFileName(this, tr("Set-point profile"), QString(),
                                                   tr("Set-points (*.json *.csv)"));
    if (!p.isEmpty()) setpoint_->setCurrentText(p);
}

void ControlPanel::addMeasured(const dev::RigBlockPtr& block) {
    if (!block) return;
    for (const dev::RigSample& s : block->samples) {
        if (!std::isfinite(s.ctrl_mode)) continue;  // a waveform run: nothing to show here
        const double v[] = {s.delta_ref_mm, s.delta_meas_mm, s.u_ctrl_V};
        table_.append(s.t_s, v);
    }
}

void ControlPanel::clear() { table_.clear(); }

void ControlPanel::refresh() {
    if (isVisible()) plot_->refresh();
}

} // namespace sma::gui
