#include "widgets/editors/parameter_labels.h"

#include <QHash>
#include <QStringList>

namespace sma::ui {

namespace {

// By the last key of the path; the few keys whose meaning depends on where they sit are
// matched on the longer path first (labelFor).
const QHash<QString, QString>& byKey() {
    static const QHash<QString, QString> m = {
        {QStringLiteral("name"), QStringLiteral("Name")},
        {QStringLiteral("description"), QStringLiteral("Description")},
        // Material constants (thesis Table 3.1 / 6.1).
        {QStringLiteral("Cva_J_per_K_mm3"), QStringLiteral("Cv,A, heat capacity of austenite (J/(K·mm³))")},
        {QStringLiteral("Cvm_J_per_K_mm3"), QStringLiteral("Cv,M, heat capacity of martensite (J/(K·mm³))")},
        {QStringLiteral("rhoA_ohm_mm"), QStringLiteral("ρA, resistivity of austenite (Ω·mm)")},
        {QStringLiteral("rhoM_ohm_mm"), QStringLiteral("ρM, resistivity of martensite (Ω·mm)")},
        {QStringLiteral("Da_MPa"), QStringLiteral("DA, Young's modulus of austenite (MPa)")},
        {QStringLiteral("Dm_MPa"), QStringLiteral("DM, Young's modulus of martensite (MPa)")},
        {QStringLiteral("CM_MPa_per_C"), QStringLiteral("CM, stress slope of Ms, Mf (MPa/°C)")},
        {QStringLiteral("CA_MPa_per_C"), QStringLiteral("CA, stress slope of As, Af (MPa/°C)")},
        {QStringLiteral("As_C"), QStringLiteral("As, austenite start (°C)")},
        {QStringLiteral("Af_C"), QStringLiteral("Af, austenite finish (°C)")},
        {QStringLiteral("Ms_C"), QStringLiteral("Ms, martensite start (°C)")},
        {QStringLiteral("Mf_C"), QStringLiteral("Mf, martensite finish (°C)")},
        {QStringLiteral("sigma_s_MPa"), QStringLiteral("σs, detwinning start stress (MPa)")},
        {QStringLiteral("sigma_f_MPa"), QStringLiteral("σf, detwinning finish stress (MPa)")},
        {QStringLiteral("eps0"), QStringLiteral("ε0, wire strain at zero load (prestrain)")},
        {QStringLiteral("eps_l"), QStringLiteral("εL, maximum recoverable strain")},
        {QStringLiteral("Theta_MPa_per_C"), QStringLiteral("Θ, thermoelastic coefficient (MPa/°C)")},
        {QStringLiteral("lambda_J_per_mm3"), QStringLiteral("λ, latent heat (J/mm³)")},
        // Wire, heat balance, electrical.
        {QStringLiteral("d_mm"), QStringLiteral("d, wire diameter (mm)")},
        {QStringLiteral("T_amb_C"), QStringLiteral("T∞, ambient temperature (°C)")},
        {QStringLiteral("model"), QStringLiteral("Convection model")},
        {QStringLiteral("h0_W_per_mm2K"), QStringLiteral("h0, convection coefficient (W/(mm²·K))")},
        {QStringLiteral("h1_W_per_mm2K_per_C2"), QStringLiteral("h1, quadratic term of h(T) (W/(mm²·K·°C²))")},
        {QStringLiteral("alpha1_per_C"), QStringLiteral("α1, linear term of h(T) (1/°C)")},
        {QStringLiteral("scale"), QStringLiteral("Scale on h (1 = as given)")},
        {QStringLiteral("cv_scale"), QStringLiteral("Scale on Cv (1 = as given)")},
        {QStringLiteral("a0_W_per_mm2K"), QStringLiteral("a0, constant term of h(T) (W/(mm²·K))")},
        {QStringLiteral("b0_W_per_mm2K_per_C"), QStringLiteral("b0, linear term of h(T) (W/(mm²·K·°C))")},
        {QStringLiteral("c0_W_per_mm2K_per_C2"), QStringLiteral("c0, quadratic term of h(T) (W/(mm²·K·°C²))")},
        {QStringLiteral("resistivity_model"), QStringLiteral("Resistivity model")},
        {QStringLiteral("R_series_ohm"), QStringLiteral("Rs, series resistance of leads and contacts (Ω)")},
        // Initial state (the known start of every run).
        {QStringLiteral("sigma0_MPa"), QStringLiteral("σ0, initial stress (MPa)")},
        {QStringLiteral("T0_C"), QStringLiteral("T0, initial temperature (°C)")},
        {QStringLiteral("xi0"), QStringLiteral("ξ0, initial martensite fraction")},
        {QStringLiteral("xiS0"), QStringLiteral("ξS0, initial detwinned fraction")},
        // Bias systems.
        {QStringLiteral("Ks_N_per_mm"), QStringLiteral("Ks, spring stiffness (N/mm)")},
        {QStringLiteral("L0_mm"), QStringLiteral("L0, unstretched wire length (mm)")},
        {QStringLiteral("E_MPa"), QStringLiteral("E, beam modulus (MPa)")},
        {QStringLiteral("thickness_mm"), QStringLiteral("Beam thickness (mm)")},
        {QStringLiteral("width_mm"), QStringLiteral("Beam width (mm)")},
        {QStringLiteral("EI_Nmm2"), QStringLiteral("EI, bending stiffness (N·mm²)")},
        {QStringLiteral("beam_length_mm"), QStringLiteral("Beam length (mm)")},
        {QStringLiteral("wire_length_mm"), QStringLiteral("Wire length (mm)")},
        {QStringLiteral("offset_mm"), QStringLiteral("Wire offset from the beam (mm)")},
        // How well the set is known (selfsense's priors).
        {QStringLiteral("h_rel_sd"), QStringLiteral("h, relative sd")},
        {QStringLiteral("Cv_rel_sd"), QStringLiteral("Cv, relative sd")},
        {QStringLiteral("transformation_T_sd_C"), QStringLiteral("Transformation temperatures, sd (°C)")},
        {QStringLiteral("R_series_sd_ohm"), QStringLiteral("Series resistance, sd (Ω)")},
        {QStringLiteral("stiffness_rel_sd"), QStringLiteral("Bias stiffness (Ks or EI), relative sd")},
        // What selfsense takes as exact (identifiability's wire cases; calibrate wire writes them).
        {QStringLiteral("rho_rel_sd"), QStringLiteral("Resistivities ρA, ρM, relative sd")},
        {QStringLiteral("sigma0_sd_MPa"), QStringLiteral("Pre-stress σ0, sd (MPa)")},
        {QStringLiteral("resistance_model_known"), QStringLiteral("Resistance model decided by a calibration")},
    };
    return m;
}

const QHash<QString, QString>& byPath() {
    static const QHash<QString, QString> m = {
        {QStringLiteral("beam.convection.scale"), QStringLiteral("Scale on the beam's h (1 = as given)")},
    };
    return m;
}

const QHash<QString, QString>& sections() {
    static const QHash<QString, QString> m = {
        {QStringLiteral("material"), QStringLiteral("Material")},
        {QStringLiteral("wire"), QStringLiteral("Wire")},
        {QStringLiteral("thermal"), QStringLiteral("Heat balance")},
        {QStringLiteral("convection"), QStringLiteral("Convection")},
        {QStringLiteral("heating"), QStringLiteral("While heating")},
        {QStringLiteral("cooling"), QStringLiteral("While cooling")},
        {QStringLiteral("electrical"), QStringLiteral("Electrical")},
        {QStringLiteral("initial_state"), QStringLiteral("Initial state")},
        {QStringLiteral("spring"), QStringLiteral("Linear spring")},
        {QStringLiteral("beam"), QStringLiteral("Cantilever beam")},
        {QStringLiteral("uncertainty"), QStringLiteral("How well the set is known (selfsense priors)")},
    };
    return m;
}

QString lastKey(const QString& path) { return path.section(QLatin1Char('.'), -1); }

} // namespace

bool hasParameterLabel(const QString& path) {
    return byPath().contains(path) || byKey().contains(lastKey(path)) || sections().contains(lastKey(path));
}

QString parameterLabel(const QString& path) {
    if (auto it = byPath().find(path); it != byPath().end()) return *it;
    const QString key = lastKey(path);
    if (auto it = byKey().find(key); it != byKey().end()) return *it;
    if (auto it = sections().find(key); it != sections().end()) return *it;
    return key;
}

QString parameterSectionTitle(const QString& key) { return sections().value(key, key); }

QString parameterToolTip(const QString& path, const json::Value& setJson) {
    QString tip = path;
    const json::Value* src = setJson.isObject() ? setJson.find("sources") : nullptr;
    if (!src || !src->isObject()) return tip;
    // The set's note on this field, else on its section ("material (Cv, rho, ...)": "...").
    const QString section = path.section(QLatin1Char('.'), 0, 0);
    QString note;
    for (const auto& [k, v] : src->asObject()) {
        if (!v.isString()) continue;
        const QString key = QString::fromStdString(k);
        if (key == path) {
            note = QString::fromStdString(v.asString());
            break;
        }
        if (note.isEmpty() && path.contains(QLatin1Char('.')) &&
            (key == section || key.startsWith(section + QLatin1String(" ("))))
            note = QString::fromStdString(v.asString());
    }
    if (!note.isEmpty()) tip += QStringLiteral("\n") + note;
    return tip;
}

} // namespace sma::ui
