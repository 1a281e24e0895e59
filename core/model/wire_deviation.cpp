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

std::string WireDeviation::describe() const {
    return "h x" + num(hScale) + ", Cv x" + num(cvScale) + ", " + (dT_C >= 0 ? "+" : "") + num(dT_C) + " °C, " +
           (Rseries_ohm >= 0 ? "+" : "") + num(Rseries_ohm) + " ohm, stiffness x" + num(stiffnessScale);
}

std::vector<std::string> WireDeviation::validate() const {
    std::vector<std::string> e;
    auto scale = [&](double v, const char* field) {
        if (!(v > 0) || !std::isfinite(v) || v > 10) e.push_back(std::string(field) + " (" + num(v) + ") must be in (0, 10]");
    };
    scale(hScale, "h_scale");
    scale(cvScale, "cv_scale");
    scale(stiffnessScale, "stiffness_scale");
    if (!std::isfinite(dT_C) || std::abs(dT_C) > 50) e.push_back("T_shift_C (" + num(dT_C) + ") must be within ±50 °C");
    if (!std::isfinite(Rseries_ohm) || Rseries_ohm < 0 || Rseries_ohm > 100)
        e.push_back("R_series_ohm (" + num(Rseries_ohm) + ") must be in [0, 100] ohm");
    return e;
}

json::Value WireDeviation::toJson() const {
    json::Value j;
    j.set("h_scale", hScale);
    j.set("cv_scale", cvScale);
    j.set("T_shift_C", dT_C);
    j.set("R_series_ohm", Rseries_ohm);
    j.set("stiffness_scale", stiffnessScale);
    return j;
}

MaterialParams deviated(const MaterialParams& p, SystemKind system, const WireDeviation& d) {
    MaterialParams q = p;
    if (system == SystemKind::Beam && q.beam.convection) q.beam.convection->scale *= d.hScale;
    else q.convection.scale *= d.hScale;
    q.cvScale *= d.cvScale;
    q.material.As += d.dT_C;
    q.material.Af += d.dT_C;
    q.material.Ms += d.dT_C;
    q.material.Mf += d.dT_C;
    q.R_series_ohm += d.Rseries_ohm;
    // sigma / s in the bias relations: Ks -> s Ks (spring), EI -> s EI (beam; the elastica
    // depends on F / EI only).
    if (system == SystemKind::Beam) q.beam.geometry.EI_Nmm2 *= d.stiffnessScale;
    else q.spring.Ks_N_per_mm *= d.stiffnessScale;
    return q;
}

} // namespace sma
