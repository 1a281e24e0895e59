#include "app/gui/calibration/temperatures_tab.h"

#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "app/gui/calibration/new_params_file.h"
#include "app/gui/calibration/params_picker.h"
#include "app/gui/calibration/status_message.h"
#include "app/gui/calibration/tab_layout.h"
#include "widgets/editors/number_edit.h"
#include "widgets/plot/phase_diagram_view.h"

namespace sma::gui {

TemperaturesTab::TemperaturesTab(QWidget* parent) : QWidget(parent) {
    auto edit = [this](const QString& tip) {
        auto* e = new ui::NumberEdit(this);
        e->setToolTip(tip);
        return e;
    };
    As_ = edit(tr("austenite start at zero stress, °C"));
    Af_ = edit(tr("austenite finish at zero stress, °C"));
    Ms_ = edit(tr("martensite start at zero stress, °C"));
    Mf_ = edit(tr("martensite finish at zero stress, °C"));
    CA_ = edit(tr("slope of the reverse (As, Af) lines, MPa/°C; empty: the set's"));
    CM_ = edit(tr("slope of the forward (Ms, Mf) lines, MPa/°C; empty: the set's"));
    sd_ = edit(tr("sd of the four values' common error, °C (a DSC reading: about 1 °C); it becomes the prior of "
                  "the selfsense estimator's temperature shift. Empty: the set's"));
    CA_->setPlaceholderText(tr("the set's"));
    CM_->setPlaceholderText(tr("the set's"));
    sd_->setPlaceholderText(tr("the set's"));
    params_ = new ParamsPicker(false, this);
    auto* fill = new QPushButton(tr("Fill from the set"), this);
    from_ = new QLineEdit(QStringLiteral("DSC (entered)"), this);
    from_->setToolTip(tr("where the values come from, recorded with them (e.g. \"DSC, 5 °C/min\")"));
    summary_ = makeResultLabel(this, 6);
    apply_ = new QPushButton(tr("Apply to parameter set…"), this);
    apply_->setEnabled(false);
    apply_->setToolTip(tr("writes the temperatures (and slopes) into a NEW parameter file, recorded under \"calibration\""));
    msg_ = new StatusMessage(this);

    auto* controls = new QWidget(this);
    auto* c = new QVBoxLayout(controls);
    c->setContentsMargins(0, 0, 0, 0);
    auto* form = new QFormLayout;
    form->addRow(tr("Parameter set"), params_);
    form->addRow(QString(), fill);
    form->addRow(tr("As (°C)"), As_);
    form->addRow(tr("Af (°C)"), Af_);
    form->addRow(tr("Ms (°C)"), Ms_);
    form->addRow(tr("Mf (°C)"), Mf_);
    form->addRow(tr("CA (MPa/°C)"), CA_);
    form->addRow(tr("CM (MPa/°C)"), CM_);
    form->addRow(tr("Uncertainty (°C)"), sd_);
    form->addRow(tr("From"), from_);
    c->addLayout(form);
    c->addWidget(summary_);
    c->addWidget(apply_);
    c->addWidget(msg_);
    c->addStretch(1);
    preview_ = new ui::PhaseDiagramView(this);
    preview_->chart()->setTitle(tr("Phase diagram preview"));
    placeBesideControls(this, controls, 320, 420, preview_);

    for (ui::NumberEdit* e : {As_, Af_, Ms_, Mf_, CA_, CM_, sd_})
        connect(e, &QLineEdit::textEdited, this, [this] { check(); });
    connect(fill, &QPushButton::clicked, this, &TemperaturesTab::fillFromSet);
    connect(apply_, &QPushButton::clicked, this, [this] {
        const QString out = askNewParamsFile(this, params_->spec(), QStringLiteral("dsc-temperatures.json"));
        if (!out.isEmpty()) applyTo(out);
    });
    fillFromSet();
}

void TemperaturesTab::setValues(const cal::TransformationTemperatures& t) {
    As_->setValue(t.As_C);
    Af_->setValue(t.Af_C);
    Ms_->setValue(t.Ms_C);
    Mf_->setValue(t.Mf_C);
    if (t.CA_MPa_per_C) CA_->setValue(*t.CA_MPa_per_C);
    else CA_->clear();
    if (t.CM_MPa_per_C) CM_->setValue(*t.CM_MPa_per_C);
    else CM_->clear();
    if (t.sd_C) sd_->setValue(*t.sd_C);
    else sd_->clear();
    check();
}

void TemperaturesTab::fillFromSet() {
    try {
        const MaterialParams p = params_->load();
        const SmaMaterial& m = p.material;
        setValues({m.As, m.Af, m.Ms, m.Mf, m.CA, m.CM, p.uncertainty.transformation_T_sd_C});
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
    }
}

std::optional<cal::TransformationTemperatures> TemperaturesTab::values(std::string* error) const {
    cal::TransformationTemperatures t;
    struct Field {
        const char* name;
        ui::NumberEdit* e;
        double* out;
    } required[] = {{"As_C", As_, &t.As_C}, {"Af_C", Af_, &t.Af_C}, {"Ms_C", Ms_, &t.Ms_C}, {"Mf_C", Mf_, &t.Mf_C}};
    for (const Field& f : required)
        if (!f.e->isNumber()) {
            *error = std::string(f.name) + ": '" + f.e->text().toStdString() + "' is not a number";
            return std::nullopt;
        } else {
            *f.out = f.e->value();
        }
    for (auto [name, e, out] : {std::tuple{"CA_MPa_per_C", CA_, &t.CA_MPa_per_C}, std::tuple{"CM_MPa_per_C", CM_, &t.CM_MPa_per_C},
                                std::tuple{"sd_C", sd_, &t.sd_C}}) {
        if (e->text().trimmed().isEmpty()) continue;
        if (!e->isNumber()) {
            *error = std::string(name) + ": '" + e->text().toStdString() + "' is not a number (leave it empty for the set's)";
            return std::nullopt;
        }
        *out = e->value();
    }
    return t;
}

bool TemperaturesTab::check() {
    check_.reset();
    values_.reset();
    apply_->setEnabled(false);
    std::string err;
    try {
        auto t = values(&err);
        if (!t) throw std::invalid_argument(err);
        check_ = cal::checkTransformationTemperatures(params_->load(), *t);
        values_ = t;
    } catch (const std::exception& e) {
        msg_->showError(QString::fromStdString(e.what()));
        summary_->clear();
        return false;
    }
    // Enough stress to show where the strips meet when they only overlap higher up.
    double sigmaMax = 300.0;
    if (check_->overlapRange_MPa && !check_->overlapsAtZeroStress)
        sigmaMax = std::clamp(std::ceil((check_->overlapRange_MPa->first + 100.0) / 100.0) * 100.0, 300.0, 1000.0);
    preview_->setMaterial(check_->material, sigmaMax);
    summary_->setText(resultText());
    msg_->showInfo(preview_->overlapText());
    apply_->setEnabled(true);
    return true;
}

QString TemperaturesTab::resultText() const {
    if (!check_) return {};
    const auto& c = *check_;
    QString range = c.overlapRange_MPa ? tr("%1 … %2 MPa").arg(c.overlapRange_MPa->first, 0, 'f', 1).arg(c.overlapRange_MPa->second, 0, 'f', 1)
                                       : tr("none up to 1000 MPa");
    QString s = tr("overlap at 0 MPa: %1\noverlap range: %2\nzone algorithm: %3")
                    .arg(c.overlapsAtZeroStress ? tr("yes (Ms > As)") : tr("no"), range,
                         c.algorithm == ZoneAlgorithm::Overlapped ? tr("overlapped (6.2.1, direction-aware)")
                                                                  : tr("separated (2.7.1–2.7.2)"));
    for (const auto& n : c.notes) s += QStringLiteral("\n• ") + QString::fromStdString(n);
    return s;
}

QString TemperaturesTab::applyTo(const QString& outPath) {
    if (!check() || !values_) return msg_->text();
    const QString from = from_->text().trimmed().isEmpty() ? QStringLiteral("DSC (entered)") : from_->text().trimmed();
    const QString err = writeNewParamsShown(
        msg_, [&] { return cal::applyTransformationTemperatures(params_->load(), *values_, from.toStdString()); }, outPath,
        params_->spec(), tr("written %1 (material.As_C … Mf_C, CA, CM; recorded under \"calibration\")").arg(outPath));
    if (err.isEmpty()) emit parameterFileWritten(outPath);
    return err;
}

void TemperaturesTab::setAppearance(const ui::PlotAppearance& a) { preview_->setAppearance(a); }

} // namespace sma::gui
