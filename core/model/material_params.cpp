#include "model/material_params.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/number_format.h"
#include "json/json_fields.h"
#include "resources/builtin_resources.h"

namespace sma {
namespace {

// The parameter set's fields, read with json::FieldReader collecting every problem with the
// dotted path of the field, so `params check` can list them all at once; a required field
// that is absent is reported here.
class FieldReader {
public:
    explicit FieldReader(std::vector<std::string>& errors)
        : errors_(errors),
          reader_([&errors](const std::string& field, const std::string& problem) { errors.push_back(field + ": " + problem); }) {}

    const json::Value* object(const json::Value& parent, const std::string& path, const std::string& key,
                              bool required) {
        if (!json::FieldReader::member(&parent, key)) {
            if (required) error(join(path, key) + ": missing (an object is required)");
            return nullptr;
        }
        return reader_.object(&parent, path, key);
    }

    double number(const json::Value* obj, const std::string& path, const std::string& key,
                  std::optional<double> fallback = std::nullopt) {
        if (obj && !json::FieldReader::member(obj, key) && !fallback)
            error(join(path, key) + ": missing (a number is required)");
        return reader_.number(obj, path, key).value_or(fallback.value_or(0.0));
    }

    std::string string(const json::Value* obj, const std::string& path, const std::string& key,
                       const std::string& fallback) {
        return reader_.string(obj, path, key).value_or(fallback);
    }

    bool boolean(const json::Value* obj, const std::string& path, const std::string& key, bool fallback) {
        return reader_.boolean(obj, path, key).value_or(fallback);
    }

    void rejectUnknown(const json::Value* obj, const std::string& path, std::initializer_list<const char*> known) {
        reader_.rejectUnknown(obj, path, known, "unknown key");
    }

    void error(std::string msg) { errors_.push_back(std::move(msg)); }

    static std::string join(const std::string& path, const std::string& key) { return json::FieldReader::join(path, key); }

private:
    std::vector<std::string>& errors_;
    json::FieldReader reader_;
};

ConvectionParams readConvection(FieldReader& r, const json::Value* obj, const std::string& path) {
    ConvectionParams c;
    if (!obj) return c;
    std::string model = r.string(obj, path, "model", "quadratic-T");
    c.scale = r.number(obj, path, "scale", 1.0);
    if (model == "quadratic-T") {
        c.model = ConvectionModel::QuadraticT;
        c.h0 = r.number(obj, path, "h0_W_per_mm2K");
        c.h1 = r.number(obj, path, "h1_W_per_mm2K_per_C2");
        r.rejectUnknown(obj, path, {"model", "scale", "h0_W_per_mm2K", "h1_W_per_mm2K_per_C2"});
    } else if (model == "heating-cooling") {
        c.model = ConvectionModel::HeatingCooling;
        for (auto [key, target] : {std::pair{"heating", &c.heating}, std::pair{"cooling", &c.cooling}}) {
            const json::Value* q = r.object(*obj, path, key, true);
            std::string p = FieldReader::join(path, key);
            target->a0 = r.number(q, p, "a0_W_per_mm2K");
            target->b0 = r.number(q, p, "b0_W_per_mm2K_per_C");
            target->c0 = r.number(q, p, "c0_W_per_mm2K_per_C2");
            r.rejectUnknown(q, p, {"a0_W_per_mm2K", "b0_W_per_mm2K_per_C", "c0_W_per_mm2K_per_C2"});
        }
        r.rejectUnknown(obj, path, {"model", "scale", "heating", "cooling"});
    } else if (model == "linear-alpha") {
        c.model = ConvectionModel::LinearAlpha;
        c.h0 = r.number(obj, path, "h0_W_per_mm2K");
        c.alpha1 = r.number(obj, path, "alpha1_per_C", 0.0);
        r.rejectUnknown(obj, path, {"model", "scale", "h0_W_per_mm2K", "alpha1_per_C"});
    } else {
        r.error(FieldReader::join(path, "model") + ": unknown convection model '" + model +
                "' (expected quadratic-T, heating-cooling or linear-alpha)");
    }
    return c;
}

InitialState readInitial(FieldReader& r, const json::Value* o, const std::string& p) {
    InitialState s;
    s.sigma0 = r.number(o, p, "sigma0_MPa");
    s.T0 = r.number(o, p, "T0_C");
    s.xi0 = r.number(o, p, "xi0");
    s.xiS0 = r.number(o, p, "xiS0");
    r.rejectUnknown(o, p, {"sigma0_MPa", "T0_C", "xi0", "xiS0"});
    return s;
}

json::Value initialJson(const InitialState& s) {
    json::Value o;
    o.set("sigma0_MPa", s.sigma0);
    o.set("T0_C", s.T0);
    o.set("xi0", s.xi0);
    o.set("xiS0", s.xiS0);
    return o;
}

void validateConvection(const ConvectionParams& c, const std::string& path, double Tamb,
                        std::vector<std::string>& e) {
    if (!(c.scale > 0) || !std::isfinite(c.scale)) e.push_back(path + ".scale (" + formatBrief(c.scale) + ") must be > 0");
    // h must stay positive over the whole operating range, else the wire would gain heat
    // from the air in proportion to how hot it is.
    auto check = [&](double T) {
        double dT = T - Tamb, h = 0;
        switch (c.model) {
        case ConvectionModel::QuadraticT: h = c.h0 + c.h1 * T * T; break;
        case ConvectionModel::LinearAlpha: h = c.h0 * (1 + c.alpha1 * dT); break;
        case ConvectionModel::HeatingCooling:
            h = std::min(c.heating.a0 + c.heating.b0 * dT + c.heating.c0 * dT * dT,
                         c.cooling.a0 + c.cooling.b0 * dT + c.cooling.c0 * dT * dT);
            break;
        }
        return h;
    };
    for (double T : {Tamb, Tamb + 50.0, Tamb + 150.0, Tamb + 300.0}) {
        double h = check(T);
        if (!(h > 0) || !std::isfinite(h)) {
            e.push_back(path + ": convection coefficient h must be > 0 on [T_amb, T_amb + 300 °C], got " +
                        formatBrief(h) + " W/(mm^2 K) at " + formatBrief(T) + " °C");
            break;
        }
        // 0.01 W/(mm^2 K) = 10^4 W/(m^2 K): forced water cooling; still air is ~10^-5.
        if (h > 1e-2) {
            e.push_back(path + ": convection coefficient h must be in (0, 0.01] W/(mm^2 K) on [T_amb, T_amb + 300 °C], got " +
                        formatBrief(h) + " W/(mm^2 K) at " + formatBrief(T) + " °C");
            break;
        }
    }
}

void validateInitial(const InitialState& s, const std::string& p, std::vector<std::string>& e) {
    if (!std::isfinite(s.sigma0) || s.sigma0 < 0)
        e.push_back(p + ".sigma0_MPa (" + formatBrief(s.sigma0) + ") must be >= 0 (a wire cannot push)");
    else if (s.sigma0 > 2000)
        e.push_back(p + ".sigma0_MPa (" + formatBrief(s.sigma0) + ") must be in [0, 2000] MPa");
    if (!std::isfinite(s.T0) || s.T0 < -100 || s.T0 > 400)
        e.push_back(p + ".T0_C (" + formatBrief(s.T0) + ") must be within [-100, 400] °C");
    if (!(s.xi0 >= 0 && s.xi0 <= 1)) e.push_back(p + ".xi0 (" + formatBrief(s.xi0) + ") must be in [0, 1]");
    if (!(s.xiS0 >= 0 && s.xiS0 <= 1)) e.push_back(p + ".xiS0 (" + formatBrief(s.xiS0) + ") must be in [0, 1]");
    else if (s.xiS0 > s.xi0 + 1e-12)
        e.push_back(p + ".xiS0 (" + formatBrief(s.xiS0) + ") must not exceed " + p + ".xi0 (" + formatBrief(s.xi0) +
                    "): stress-induced martensite is part of all martensite");
}

// A spread must be positive (zero would make the estimator's prior singular) and below the
// point where the parameter stops meaning anything: the estimator clamps h to x0.3..x3, Cv to
// x0.5..x2, the shift to ±25 °C, R_s to ±3 Ω and the stiffness to x0.5..x2.
void validateUncertainty(const ParameterUncertainty& u, std::vector<std::string>& e) {
    auto within = [&](double v, const char* field, double hi, const char* unit) {
        if (!(v > 0) || !(v <= hi))
            e.push_back(std::string("uncertainty.") + field + " (" + formatBrief(v) + ") must be in (0, " + formatBrief(hi) + "]" + unit);
    };
    within(u.h_rel_sd, "h_rel_sd", 1.0, "");
    within(u.Cv_rel_sd, "Cv_rel_sd", 0.5, "");
    within(u.transformation_T_sd_C, "transformation_T_sd_C", 20.0, " °C");
    within(u.R_series_sd_ohm, "R_series_sd_ohm", 3.0, " Ω");
    within(u.stiffness_rel_sd, "stiffness_rel_sd", 0.3, "");
    within(u.rho_rel_sd, "rho_rel_sd", 0.3, "");
    within(u.sigma0_sd_MPa, "sigma0_sd_MPa", 200.0, " MPa");
}

// The "material" section (Table 3.1 / 6.1 and the constants the thesis leaves out).
SmaMaterial readMaterial(FieldReader& r, const json::Value* m) {
    SmaMaterial mm;
    mm.Cva = r.number(m, "material", "Cva_J_per_K_mm3");
    mm.Cvm = r.number(m, "material", "Cvm_J_per_K_mm3");
    mm.rhoA = r.number(m, "material", "rhoA_ohm_mm");
    mm.rhoM = r.number(m, "material", "rhoM_ohm_mm");
    mm.Da = r.number(m, "material", "Da_MPa");
    mm.Dm = r.number(m, "material", "Dm_MPa");
    mm.CM = r.number(m, "material", "CM_MPa_per_C");
    mm.CA = r.number(m, "material", "CA_MPa_per_C");
    mm.As = r.number(m, "material", "As_C");
    mm.Af = r.number(m, "material", "Af_C");
    mm.Ms = r.number(m, "material", "Ms_C");
    mm.Mf = r.number(m, "material", "Mf_C");
    mm.sigma_s = r.number(m, "material", "sigma_s_MPa");
    mm.sigma_f = r.number(m, "material", "sigma_f_MPa");
    mm.eps0 = r.number(m, "material", "eps0");
    mm.eps_l = r.number(m, "material", "eps_l");
    mm.Theta = r.number(m, "material", "Theta_MPa_per_C");
    mm.lambda = r.number(m, "material", "lambda_J_per_mm3");
    r.rejectUnknown(m, "material",
                    {"Cva_J_per_K_mm3", "Cvm_J_per_K_mm3", "rhoA_ohm_mm", "rhoM_ohm_mm", "Da_MPa", "Dm_MPa",
                     "CM_MPa_per_C", "CA_MPa_per_C", "As_C", "Af_C", "Ms_C", "Mf_C", "sigma_s_MPa",
                     "sigma_f_MPa", "eps0", "eps_l", "Theta_MPa_per_C", "lambda_J_per_mm3"});
    return mm;
}

// The optional "beam" section into p.beam (Table 3.3, 4.4.1; its own convection and start).
void readBeam(FieldReader& r, const json::Value* b, BeamParams& beam) {
    auto& g = beam.geometry;
    BeamGeometry def;
    g.E_MPa = r.number(b, "beam", "E_MPa", def.E_MPa);
    g.thickness_mm = r.number(b, "beam", "thickness_mm", def.thickness_mm);
    g.width_mm = r.number(b, "beam", "width_mm", def.width_mm);
    g.EI_Nmm2 = r.number(b, "beam", "EI_Nmm2", def.EI_Nmm2);
    g.beamLength_mm = r.number(b, "beam", "beam_length_mm", def.beamLength_mm);
    g.wireSpan_mm = r.number(b, "beam", "wire_length_mm", def.wireSpan_mm);
    g.offset_mm = r.number(b, "beam", "offset_mm", def.offset_mm);
    if (const json::Value* c = r.object(*b, "beam", "convection", false))
        beam.convection = readConvection(r, c, "beam.convection");
    if (const json::Value* i = r.object(*b, "beam", "initial_state", false))
        beam.initial = readInitial(r, i, "beam.initial_state");
    r.rejectUnknown(b, "beam",
                    {"E_MPa", "thickness_mm", "width_mm", "EI_Nmm2", "beam_length_mm", "wire_length_mm",
                     "offset_mm", "convection", "initial_state"});
}

// The optional "uncertainty" section: how well the set is known (the selfsense priors).
ParameterUncertainty readUncertainty(FieldReader& r, const json::Value* u) {
    const ParameterUncertainty def;
    ParameterUncertainty pu;
    pu.h_rel_sd = r.number(u, "uncertainty", "h_rel_sd", def.h_rel_sd);
    pu.Cv_rel_sd = r.number(u, "uncertainty", "Cv_rel_sd", def.Cv_rel_sd);
    pu.transformation_T_sd_C = r.number(u, "uncertainty", "transformation_T_sd_C", def.transformation_T_sd_C);
    pu.R_series_sd_ohm = r.number(u, "uncertainty", "R_series_sd_ohm", def.R_series_sd_ohm);
    pu.stiffness_rel_sd = r.number(u, "uncertainty", "stiffness_rel_sd", def.stiffness_rel_sd);
    pu.rho_rel_sd = r.number(u, "uncertainty", "rho_rel_sd", def.rho_rel_sd);
    pu.sigma0_sd_MPa = r.number(u, "uncertainty", "sigma0_sd_MPa", def.sigma0_sd_MPa);
    pu.resistance_model_known = r.boolean(u, "uncertainty", "resistance_model_known", def.resistance_model_known);
    r.rejectUnknown(u, "uncertainty",
                    {"h_rel_sd", "Cv_rel_sd", "transformation_T_sd_C", "R_series_sd_ohm", "stiffness_rel_sd",
                     "rho_rel_sd", "sigma0_sd_MPa", "resistance_model_known"});
    return pu;
}

} // namespace

json::Value convectionJson(const ConvectionParams& c) {
    json::Value o;
    switch (c.model) {
    case ConvectionModel::QuadraticT:
        o.set("model", "quadratic-T");
        o.set("h0_W_per_mm2K", c.h0);
        o.set("h1_W_per_mm2K_per_C2", c.h1);
        break;
    case ConvectionModel::HeatingCooling: {
        o.set("model", "heating-cooling");
        auto q = [](const QuadraticH& h) {
            json::Value v;
            v.set("a0_W_per_mm2K", h.a0);
            v.set("b0_W_per_mm2K_per_C", h.b0);
            v.set("c0_W_per_mm2K_per_C2", h.c0);
            return v;
        };
        o.set("heating", q(c.heating));
        o.set("cooling", q(c.cooling));
        break;
    }
    case ConvectionModel::LinearAlpha:
        o.set("model", "linear-alpha");
        o.set("h0_W_per_mm2K", c.h0);
        o.set("alpha1_per_C", c.alpha1);
        break;
    }
    if (c.scale != 1.0) o.set("scale", c.scale);
    return o;
}

std::vector<std::string> MaterialParams::validate() const {
    std::vector<std::string> e;
    const auto& m = material;
    // Physical ranges (docs/parameter-ranges in README "File formats"): wide enough for every
    // NiTi-type alloy and rig, narrow enough that a typo by orders of magnitude (1e308, 1e-300)
    // is caught here rather than as NaN rows of a simulation.
    auto within = [&](double v, const std::string& field, double lo, double hi, const char* unit) {
        if (!(v >= lo && v <= hi))
            e.push_back(field + " (" + formatBrief(v) + ") must be in [" + formatBrief(lo) + ", " + formatBrief(hi) + "]" + unit);
    };
    within(m.Cva, "material.Cva_J_per_K_mm3", 1e-4, 0.1, " J/(K mm^3)");
    within(m.Cvm, "material.Cvm_J_per_K_mm3", 1e-4, 0.1, " J/(K mm^3)");
    within(m.rhoA, "material.rhoA_ohm_mm", 1e-5, 1e-2, " ohm mm");
    within(m.rhoM, "material.rhoM_ohm_mm", 1e-5, 1e-2, " ohm mm");
    within(m.Da, "material.Da_MPa", 1e3, 3e5, " MPa");
    within(m.Dm, "material.Dm_MPa", 1e3, 3e5, " MPa");
    within(m.CM, "material.CM_MPa_per_C", 0.1, 100, " MPa/°C");
    within(m.CA, "material.CA_MPa_per_C", 0.1, 100, " MPa/°C");
    for (auto [v, f] : {std::pair{m.Mf, "material.Mf_C"}, std::pair{m.Ms, "material.Ms_C"}, std::pair{m.As, "material.As_C"},
                        std::pair{m.Af, "material.Af_C"}})
        within(v, f, -150, 250, " °C");
    within(m.sigma_f, "material.sigma_f_MPa", 0, 2000, " MPa");
    if (m.sigma_s > 2000) within(m.sigma_s, "material.sigma_s_MPa", 0, 2000, " MPa");
    if (!(m.Mf < m.Ms))
        e.push_back("material.Mf_C (" + formatBrief(m.Mf) + ") must be below material.Ms_C (" + formatBrief(m.Ms) + ")");
    if (!(m.As < m.Af))
        e.push_back("material.As_C (" + formatBrief(m.As) + ") must be below material.Af_C (" + formatBrief(m.Af) + ")");
    if (!(m.sigma_s < m.sigma_f))
        e.push_back("material.sigma_s_MPa (" + formatBrief(m.sigma_s) + ") must be below material.sigma_f_MPa (" +
                    formatBrief(m.sigma_f) + ")");
    if (!(m.sigma_s >= 0)) e.push_back("material.sigma_s_MPa (" + formatBrief(m.sigma_s) + ") must be >= 0");
    if (!(m.eps0 > 0 && m.eps0 < 0.1)) e.push_back("material.eps0 (" + formatBrief(m.eps0) + ") must be in (0, 0.1)");
    if (!(m.eps_l > 0 && m.eps_l < 0.1)) e.push_back("material.eps_l (" + formatBrief(m.eps_l) + ") must be in (0, 0.1)");
    if (!std::isfinite(m.Theta) || std::abs(m.Theta) > 100)
        e.push_back("material.Theta_MPa_per_C (" + formatBrief(m.Theta) + ") must be finite and |Theta| <= 100");
    within(m.lambda, "material.lambda_J_per_mm3", 0, 1, " J/mm^3");
    within(d_mm, "wire.d_mm", 0.01, 5, " mm");
    if (!std::isfinite(T_amb_C) || T_amb_C < -50 || T_amb_C > 100)
        e.push_back("thermal.T_amb_C (" + formatBrief(T_amb_C) + ") must be within [-50, 100] °C");
    validateConvection(convection, "thermal.convection", T_amb_C, e);
    if (!(cvScale > 0) || !(cvScale <= 10)) e.push_back("thermal.cv_scale (" + formatBrief(cvScale) + ") must be in (0, 10]");
    within(R_series_ohm, "electrical.R_series_ohm", 0, 1000, " ohm");
    validateInitial(initial, "initial_state", e);
    within(spring.Ks_N_per_mm, "spring.Ks_N_per_mm", 1e-4, 1e3, " N/mm");
    within(spring.L0_mm, "spring.L0_mm", 1, 1e4, " mm");
    const auto& g = beam.geometry;
    within(g.E_MPa, "beam.E_MPa", 1, 1e6, " MPa");
    within(g.thickness_mm, "beam.thickness_mm", 0.01, 100, " mm");
    within(g.width_mm, "beam.width_mm", 0.1, 1000, " mm");
    within(g.EI_Nmm2, "beam.EI_Nmm2", 1e-3, 1e9, " N mm^2");
    within(g.beamLength_mm, "beam.beam_length_mm", 1, 1e4, " mm");
    within(g.wireSpan_mm, "beam.wire_length_mm", 1, 1e4, " mm");
    within(g.offset_mm, "beam.offset_mm", 0.01, 1000, " mm");
    if (g.wireSpan_mm > g.beamLength_mm)
        e.push_back("beam.wire_length_mm (" + formatBrief(g.wireSpan_mm) + ") must not exceed beam.beam_length_mm (" +
                    formatBrief(g.beamLength_mm) + ")");
    if (beam.convection) validateConvection(*beam.convection, "beam.convection", T_amb_C, e);
    if (beam.initial) validateInitial(*beam.initial, "beam.initial_state", e);
    validateUncertainty(uncertainty, e);
    return e;
}

void MaterialParams::validateOrThrow(const std::string& source) const {
    auto e = validate();
    if (e.empty()) return;
    std::string msg = "invalid parameter set '" + name + "'" +
                      (source.empty() || source == name ? std::string() : " (" + excerpt(source) + ")") + ":";
    for (const auto& s : e) msg += "\n  " + s;
    throw std::invalid_argument(msg);
}

MaterialParams MaterialParams::fromJson(const json::Value& v) {
    std::vector<std::string> errors;
    FieldReader r(errors);
    if (!v.isObject()) throw std::invalid_argument("parameter set: the top level must be a JSON object");
    MaterialParams p;
    p.name = r.string(&v, "", "name", "unnamed");
    p.description = r.string(&v, "", "description", "");

    p.material = readMaterial(r, r.object(v, "", "material", true));
    const json::Value* w = r.object(v, "", "wire", true);
    p.d_mm = r.number(w, "wire", "d_mm");
    r.rejectUnknown(w, "wire", {"d_mm"});

    const json::Value* t = r.object(v, "", "thermal", true);
    p.T_amb_C = r.number(t, "thermal", "T_amb_C");
    p.cvScale = r.number(t, "thermal", "cv_scale", 1.0);
    if (t) p.convection = readConvection(r, r.object(*t, "thermal", "convection", true), "thermal.convection");
    r.rejectUnknown(t, "thermal", {"T_amb_C", "cv_scale", "convection"});

    if (const json::Value* el = r.object(v, "", "electrical", false)) {
        std::string model = r.string(el, "electrical", "resistivity_model", "mixture");
        if (model == "mixture") p.resistivity = ResistivityModel::Mixture;
        else if (model == "modified") p.resistivity = ResistivityModel::Modified;
        else errors.push_back("electrical.resistivity_model: '" + model + "' is not one of mixture, modified");
        p.R_series_ohm = r.number(el, "electrical", "R_series_ohm", 0.0);
        r.rejectUnknown(el, "electrical", {"resistivity_model", "R_series_ohm"});
    }

    p.initial = readInitial(r, r.object(v, "", "initial_state", true), "initial_state");

    const json::Value* s = r.object(v, "", "spring", true);
    p.spring.Ks_N_per_mm = r.number(s, "spring", "Ks_N_per_mm");
    p.spring.L0_mm = r.number(s, "spring", "L0_mm");
    r.rejectUnknown(s, "spring", {"Ks_N_per_mm", "L0_mm"});

    if (const json::Value* b = r.object(v, "", "beam", false)) readBeam(r, b, p.beam);
    if (const json::Value* u = r.object(v, "", "uncertainty", false)) p.uncertainty = readUncertainty(r, u);
    r.rejectUnknown(&v, "",
                    {"name", "description", "material", "wire", "thermal", "electrical", "initial_state",
                     "spring", "beam", "uncertainty", "sources", "calibration", "format"});
    for (const char* keep : {"sources", "calibration"})
        if (const json::Value* x = v.find(keep)) p.extra.set(keep, *x);

    if (!errors.empty()) {
        std::string msg = "parameter set '" + p.name + "':";
        for (const auto& e : errors) msg += "\n  " + e;
        throw std::invalid_argument(msg);
    }
    return p;
}

json::Value MaterialParams::toJson() const {
    json::Value o;
    o.set("name", name);
    if (!description.empty()) o.set("description", description);
    const auto& m = material;
    json::Value mj;
    mj.set("Cva_J_per_K_mm3", m.Cva);
    mj.set("Cvm_J_per_K_mm3", m.Cvm);
    mj.set("rhoA_ohm_mm", m.rhoA);
    mj.set("rhoM_ohm_mm", m.rhoM);
    mj.set("Da_MPa", m.Da);
    mj.set("Dm_MPa", m.Dm);
    mj.set("CM_MPa_per_C", m.CM);
    mj.set("CA_MPa_per_C", m.CA);
    mj.set("As_C", m.As);
    mj.set("Af_C", m.Af);
    mj.set("Ms_C", m.Ms);
    mj.set("Mf_C", m.Mf);
    mj.set("sigma_s_MPa", m.sigma_s);
    mj.set("sigma_f_MPa", m.sigma_f);
    mj.set("eps0", m.eps0);
    mj.set("eps_l", m.eps_l);
    mj.set("Theta_MPa_per_C", m.Theta);
    mj.set("lambda_J_per_mm3", m.lambda);
    o.set("material", mj);
    json::Value w;
    w.set("d_mm", d_mm);
    o.set("wire", w);
    json::Value t;
    t.set("T_amb_C", T_amb_C);
    if (cvScale != 1.0) t.set("cv_scale", cvScale);
    t.set("convection", convectionJson(convection));
    o.set("thermal", t);
    json::Value el;
    el.set("resistivity_model", resistivity == ResistivityModel::Mixture ? "mixture" : "modified");
    el.set("R_series_ohm", R_series_ohm);
    o.set("electrical", el);
    o.set("initial_state", initialJson(initial));
    json::Value s;
    s.set("Ks_N_per_mm", spring.Ks_N_per_mm);
    s.set("L0_mm", spring.L0_mm);
    o.set("spring", s);
    json::Value b;
    const auto& g = beam.geometry;
    b.set("E_MPa", g.E_MPa);
    b.set("thickness_mm", g.thickness_mm);
    b.set("width_mm", g.width_mm);
    b.set("EI_Nmm2", g.EI_Nmm2);
    b.set("beam_length_mm", g.beamLength_mm);
    b.set("wire_length_mm", g.wireSpan_mm);
    b.set("offset_mm", g.offset_mm);
    if (beam.convection) b.set("convection", convectionJson(*beam.convection));
    if (beam.initial) b.set("initial_state", initialJson(*beam.initial));
    o.set("beam", b);
    o.set("uncertainty", uncertaintyJson(uncertainty));
    if (extra.isObject())
        for (const auto& [k, val] : extra.asObject()) o.set(k, val);
    return o;
}

json::Value uncertaintyJson(const ParameterUncertainty& u) {
    json::Value j;
    j.set("h_rel_sd", u.h_rel_sd);
    j.set("Cv_rel_sd", u.Cv_rel_sd);
    j.set("transformation_T_sd_C", u.transformation_T_sd_C);
    j.set("R_series_sd_ohm", u.R_series_sd_ohm);
    j.set("stiffness_rel_sd", u.stiffness_rel_sd);
    j.set("rho_rel_sd", u.rho_rel_sd);
    j.set("sigma0_sd_MPa", u.sigma0_sd_MPa);
    j.set("resistance_model_known", u.resistance_model_known);
    return j;
}

MaterialParams loadParams(const std::string& spec) {
    if (auto text = resources::builtin("params", spec)) {
        return MaterialParams::fromJson(json::parse(*text));
    }
    json::Value v;
    try {
        v = json::parseFile(spec, InputKind::ParameterSet);
    } catch (const json::ParseError& e) {
        throw std::invalid_argument(e.what());
    } catch (const std::exception& e) {
        std::string names;
        for (const auto& n : builtinParamNames()) names += (names.empty() ? "" : ", ") + n;
        throw std::invalid_argument("parameter set '" + spec + "' is neither a builtin (" + names +
                                    ") nor a readable file: " + e.what());
    }
    try {
        MaterialParams p = MaterialParams::fromJson(v);
        return p;
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(spec + ": " + e.what());
    }
}

std::vector<std::string> builtinParamNames() { return resources::builtinNames("params"); }

} // namespace sma
