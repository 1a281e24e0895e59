#include "app/gui/filter_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include <cmath>

#include "app/session/onboard_estimator.h"
#include "widgets/editors/number_edit.h"

namespace sma::gui {

namespace {
QString describeFilter(const std::string& n) {
    if (n == "selfsense") return QObject::tr("selfsense — recommended (manifold UKF with parameter states)");
    if (n == "ekf-implicit") return QObject::tr("ekf-implicit — thesis EKF, implicit (ch. 4)");
    if (n == "ekf-explicit") return QObject::tr("ekf-explicit — thesis EKF, explicit (ch. 4)");
    if (n == "ukf") return QObject::tr("ukf — thesis UKF (ch. 5)");
    if (n == "ekf-varq") return QObject::tr("ekf-varq — thesis EKF, variable Q (ch. 6)");
    if (n == "ekf-aug") return QObject::tr("ekf-aug — thesis EKF, augmented (ch. 6)");
    if (n == "openloop") return QObject::tr("openloop — the model without measurements (baseline)");
    if (n.rfind(est::kAnnPrefix, 0) == 0)
        return QObject::tr("%1 — trained network (thesis 6.3)").arg(QString::fromStdString(n));
    if (n == "onboard") return QObject::tr("onboard — the Arduino's own EKF; the host records and displays it");
    return QString::fromStdString(n);
}
} // namespace

FilterPanel::FilterPanel(QWidget* parent) : QWidget(parent) {
    auto* lay = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    filter_ = new QComboBox(this);
    for (const auto& n : app::sessionFilterNames()) filter_->addItem(describeFilter(n), QString::fromStdString(n));
    filter_->setCurrentIndex(filter_->findData(QStringLiteral("selfsense")));
    // The descriptions are long: the combo does not widen the Setup dock for them (the popup shows them whole).
    filter_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    filter_->setMinimumContentsLength(22);
    const est::EstimatorSettings defaults;
    processNoise_ = new ui::NumberEdit(defaults.q, this);
    processNoise_->setToolTip(tr("Process noise, Q = q I on [T, σ] (thesis 4.3.3)"));
    measurementVariance_ = new ui::NumberEdit(defaults.r, this);
    measurementVariance_->setToolTip(tr("Measurement variance of R in Ω² (0.0025 = 0.05 Ω standard deviation). A rig that knows its "
                      "channel noise (the simulated rig; conditioning.channel_noise_V in a rig file) sends var(R) "
                      "with every sample instead, and this value is used only where it does not."));
    regen_ = new QCheckBox(tr("regenerate sigma points (ukf)"), this);
    system_ = new QComboBox(this);
    system_->addItem(tr("linear spring"), int(SystemKind::Spring));
    system_->addItem(tr("cantilever beam"), int(SystemKind::Beam));
    form->addRow(tr("Filter"), filter_);
    form->addRow(tr("q"), processNoise_);
    form->addRow(tr("r (Ω²)"), measurementVariance_);
    form->addRow(QString(), regen_);
    form->addRow(tr("Bias system"), system_);
    lay->addLayout(form);

    auto* pbox = new QGroupBox(tr("Parameter set"), this);
    auto* pl = new QVBoxLayout(pbox);
    params_ = new QLabel(pbox);
    params_->setWordWrap(true);
    auto* edit = new QPushButton(tr("Edit, load or pick a builtin…"), pbox);
    pl->addWidget(params_);
    pl->addWidget(edit);
    lay->addWidget(pbox);

    lay->addWidget(buildInitialStateBox());
    lay->addWidget(buildUncertaintyBox());
    lay->addStretch();

    connect(filter_, &QComboBox::currentIndexChanged, this, &FilterPanel::changed);
    connect(processNoise_, &QLineEdit::textEdited, this, &FilterPanel::changed);
    connect(measurementVariance_, &QLineEdit::textEdited, this, &FilterPanel::changed);
    connect(regen_, &QCheckBox::toggled, this, &FilterPanel::changed);
    connect(system_, &QComboBox::currentIndexChanged, this, [this] {
        emit systemChanged(system());
        emit changed();
    });
    connect(edit, &QPushButton::clicked, this, &FilterPanel::editParamsRequested);
    connectSetFields();
}

QGroupBox* FilterPanel::buildInitialStateBox() {
    auto* ibox = new QGroupBox(tr("Initial state (initial_state of the set)"), this);
    auto* il = new QFormLayout(ibox);
    T0_ = new ui::NumberEdit(ibox);
    sigma0_ = new ui::NumberEdit(ibox);
    xi0_ = new ui::NumberEdit(ibox);
    xiS0_ = new ui::NumberEdit(ibox);
    il->addRow(tr("T0 (°C)"), T0_);
    il->addRow(tr("σ0 (MPa)"), sigma0_);
    il->addRow(tr("ξ0"), xi0_);
    il->addRow(tr("ξs0"), xiS0_);
    return ibox;
}

QGroupBox* FilterPanel::buildUncertaintyBox() {
    // The selfsense priors are a statement about the wire, so they are fields of the set
    // (docs/selfsense-estimator.md, "Priors from the parameter set"); the calibrations fill them.
    auto* ubox = new QGroupBox(tr("How well the set is known (selfsense priors)"), this);
    ubox->setToolTip(tr("The spread selfsense allows each parameter around the set's value: what it may learn "
                        "from the resistance and how far. Tighter after a calibration (stiffness, heat fit, DSC) "
                        "gives better estimates; a spread that is too tight leaves an error the resistance "
                        "cannot correct. Fields of the set's \"uncertainty\" section."));
    auto* ul = new QFormLayout(ubox);
    auto known = [ubox](const QString& tip) {
        auto* e = new ui::NumberEdit(ubox);
        e->setToolTip(tip);
        return e;
    };
    hSd_ = known(tr("relative sd of the heat-transfer coefficient h (0.2 = ±20 %; a heat fit: about 0.05)"));
    cvSd_ = known(tr("relative sd of the heat capacity Cv (0.1 = ±10 %)"));
    tSd_ = known(tr("sd of a common shift of As, Af, Ms, Mf, °C (DSC: about 1)"));
    rsSd_ = known(tr("sd of an extra series resistance (leads, contacts), Ω"));
    kSd_ = known(tr("relative sd of the bias stiffness, spring Ks or beam EI (calibrated: the fit's interval; "
                    "an uncalibrated spring: 0.05)"));
    ul->addRow(tr("h, relative sd"), hSd_);
    ul->addRow(tr("Cv, relative sd"), cvSd_);
    ul->addRow(tr("As…Mf, sd (°C)"), tSd_);
    ul->addRow(tr("Series R, sd (Ω)"), rsSd_);
    ul->addRow(tr("Stiffness, relative sd"), kSd_);
    return ubox;
}

// Each field of the set edited here: named after its JSON key (tests find it by that), and
// every edit reported as fieldEdited(key, text).
void FilterPanel::connectSetFields() {
    const std::pair<ui::NumberEdit*, const char*> fields[] = {{T0_, "initial_state.T0_C"},
                                                              {sigma0_, "initial_state.sigma0_MPa"},
                                                              {xi0_, "initial_state.xi0"},
                                                              {xiS0_, "initial_state.xiS0"},
                                                              {hSd_, "uncertainty.h_rel_sd"},
                                                              {cvSd_, "uncertainty.Cv_rel_sd"},
                                                              {tSd_, "uncertainty.transformation_T_sd_C"},
                                                              {rsSd_, "uncertainty.R_series_sd_ohm"},
                                                              {kSd_, "uncertainty.stiffness_rel_sd"}};
    for (auto [e, name] : fields) {
        e->setObjectName(QString::fromLatin1(name));  // the set's field it edits (tests find it by that)
        connect(e, &QLineEdit::textEdited, this, [this, n = QString::fromLatin1(name)](const QString& t) {
            emit fieldEdited(n, t);
        });
    }
}

app::FilterChoice FilterPanel::choice() const {
    app::FilterChoice c;
    c.name = filter_->currentData().toString().toStdString();
    c.settings.q = processNoise_->value();
    c.settings.r = measurementVariance_->value();
    c.settings.regenerateSigmaPoints = regen_->isChecked();
    return c;
}

void FilterPanel::addFilter(const QString& name) {
    if (filter_->findData(name) < 0) filter_->addItem(describeFilter(name.toStdString()), name);
    filter_->setCurrentIndex(filter_->findData(name));
}

void FilterPanel::setChoice(const app::FilterChoice& c) {
    const QString name = QString::fromStdString(c.name);
    if (filter_->findData(name) < 0 && name.startsWith(QLatin1String(est::kAnnPrefix))) addFilter(name);
    const int i = filter_->findData(name);
    if (i >= 0) filter_->setCurrentIndex(i);
    processNoise_->setValue(c.settings.q);
    measurementVariance_->setValue(c.settings.r);
    regen_->setChecked(c.settings.regenerateSigmaPoints);
}

SystemKind FilterPanel::system() const { return SystemKind(system_->currentData().toInt()); }

void FilterPanel::setSystem(SystemKind k) { system_->setCurrentIndex(system_->findData(int(k))); }

void FilterPanel::showParams(const QString& name, bool valid, const QString& firstError, const InitialState& init,
                             const ParameterUncertainty& known) {
    params_->setText(valid ? QStringLiteral("<b>%1</b> — valid").arg(name.toHtmlEscaped())
                           : QStringLiteral("<b>%1</b> — <span style='color:#d55e00'>%2</span>")
                                 .arg(name.toHtmlEscaped(), firstError.toHtmlEscaped()));
    for (auto [e, v] : {std::pair{T0_, init.T0}, {sigma0_, init.sigma0}, {xi0_, init.xi0}, {xiS0_, init.xiS0},
                        {hSd_, known.h_rel_sd}, {cvSd_, known.Cv_rel_sd}, {tSd_, known.transformation_T_sd_C},
                        {rsSd_, known.R_series_sd_ohm}, {kSd_, known.stiffness_rel_sd}})
        if (!e->hasFocus()) e->setValue(v);
}

void FilterPanel::setRunning(bool running) { setEnabled(!running); }

} // namespace sma::gui
