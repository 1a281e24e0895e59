#include "model/wire_deviation.h"

#include <cmath>
#include <cstdio>

namespace sma {

namespace {
std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}
} // namespace

bool isNoDeviation(const ModelAdjust& d) {
    return d.hScale == 1.0 && d.cvScale == 1.0 && d.dTtr_C == 0.0 && d.Rseries_ohm == 0.0 && d.stiffScale == 1.0;
}

std::string describeDeviation(const ModelAdjust& d) {
    return "h x" + num(d.hScale) + ", Cv x" + num(d.cvScale) + ", " + (d.dTtr_C >= 0 ? "+" : "") + num(d.dTtr_C) +
           " °C, " + (d.Rseries_ohm >= 0 ? "+" : "") + num(d.Rseries_ohm) + " ohm, stiffness x" + num(d.stiffScale);
}

std::vector<std::string> validateDeviation(const ModelAdjust& d) {
    std::vector<std::string> e;
    auto scale = [&](double v, const char* field) {
        if (!(v > 0) || !std::isfinite(v) || v > 10) e.push_back(std::string(field) + " (" + num(v) + ") must be in (0, 10]");
    };
    scale(d.hScale, "h_scale");
    scale(d.cvScale, "cv_scale");
    scale(d.stiffScale, "stiffness_scale");
    if (!std::isfinite(d.dTtr_C) || std::abs(d.dTtr_C) > 50)
        e.push_back("T_shift_C (" + num(d.dTtr_C) + ") must be within ±50 °C");
    if (!std::isfinite(d.Rseries_ohm) || d.Rseries_ohm < 0 || d.Rseries_ohm > 100)
        e.push_back("R_series_ohm (" + num(d.Rseries_ohm) + ") must be in [0, 100] ohm");
    return e;
}

json::Value deviationJson(const ModelAdjust& d) {
    json::Value j;
    j.set("h_scale", d.hScale);
    j.set("cv_scale", d.cvScale);
    j.set("T_shift_C", d.dTtr_C);
    j.set("R_series_ohm", d.Rseries_ohm);
    j.set("stiffness_scale", d.stiffScale);
    return j;
}

MaterialParams deviated(const MaterialParams& p, SystemKind system, const ModelAdjust& d) {
    MaterialParams q = p;
    if (system == SystemKind::Beam && q.beam.convection) q.beam.convection->scale *= d.hScale;
    else q.convection.scale *= d.hScale;
    q.cvScale *= d.cvScale;
    q.material.As += d.dTtr_C;
    q.material.Af += d.dTtr_C;
    q.material.Ms += d.dTtr_C;
    q.material.Mf += d.dTtr_C;
    q.R_series_ohm += d.Rseries_ohm;
    // sigma / s in the bias relations: Ks -> s Ks (spring), EI -> s EI (beam; the elastica
    // depends on F / EI only).
    if (system == SystemKind::Beam) q.beam.geometry.EI_Nmm2 *= d.stiffScale;
    else q.spring.Ks_N_per_mm *= d.stiffScale;
    return q;
}

} // namespace sma
