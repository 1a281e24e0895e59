#include "analysis/evaluation_targets.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace sma::analysis {

namespace {

ModelAdjust adjust(double h, double cv, double dT, double Rs, double ks) {
    ModelAdjust a;
    a.hScale = h;
    a.cvScale = cv;
    a.dTtr_C = dT;
    a.Rseries_ohm = Rs;
    a.stiffScale = ks;
    return a;
}

std::string fmt(const char* f, double a, double b) {
    char buf[160];
    std::snprintf(buf, sizeof buf, f, a, b);
    return buf;
}

// SplitMix64 (Steele, Lea, Flood 2014): a tiny generator whose sequence is fixed by its
// definition, unlike std::normal_distribution's, so a seed names the same wire everywhere.
std::uint64_t splitMix(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double uniform01(std::uint64_t& s) { return (double(splitMix(s) >> 11) + 0.5) * 0x1.0p-53; }

// Box-Muller: one standard normal from two uniforms.
double standardNormal(std::uint64_t& s) {
    const double u1 = uniform01(s), u2 = uniform01(s);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

} // namespace

ModelAdjust priorDraw(const ParameterUncertainty& u, std::uint64_t seed) {
    std::uint64_t s = seed * 0x2545F4914F6CDD1Dull + 0x5851F42D4C957F2Dull;
    ModelAdjust a;
    a.hScale = std::exp(u.h_rel_sd * standardNormal(s));
    a.cvScale = std::exp(u.Cv_rel_sd * standardNormal(s));
    a.dTtr_C = u.transformation_T_sd_C * standardNormal(s);
    // Leads and contacts only add resistance: the half of the prior a wire can have.
    a.Rseries_ohm = u.R_series_sd_ohm * std::abs(standardNormal(s));
    a.stiffScale = std::exp(u.stiffness_rel_sd * standardNormal(s));
    return a;
}

const std::vector<PlantCase>& plantCases() {
    static const std::vector<PlantCase> c{
        {"matched", "the wire is the filter's set", adjust(1, 1, 0, 0, 1)},
        {"h0.9", "convection coefficient h x 0.9", adjust(0.9, 1, 0, 0, 1)},
        {"h1.3", "convection coefficient h x 1.3", adjust(1.3, 1, 0, 0, 1)},
        {"cv0.9", "volumetric heat capacity Cv x 0.9", adjust(1, 0.9, 0, 0, 1)},
        {"T+5", "As, Af, Ms, Mf all 5 °C higher", adjust(1, 1, 5, 0, 1)},
        {"rs0.2", "0.2 ohm of leads and contacts in series", adjust(1, 1, 0, 0.2, 1)},
        {"ks1.05", "bias stiffness (Ks or EI) x 1.05", adjust(1, 1, 0, 0, 1.05)},
        {"combined", "h x 0.9, Cv x 0.9 and +5 °C together", adjust(0.9, 0.9, 5, 0, 1)},
        {"prior", "a wire drawn per seed from the set's stated uncertainty (tests the band)", adjust(1, 1, 0, 0, 1),
         true},
    };
    return c;
}

const PlantCase& plantCase(const std::string& name) {
    std::string known;
    for (const PlantCase& c : plantCases()) {
        if (c.name == name) return c;
        known += (known.empty() ? "" : ", ") + c.name;
    }
    throw std::invalid_argument("unknown plant case '" + name.substr(0, 40) + "' (one of: " + known + ")");
}

Verdict runVerdict(SystemKind system, const std::string& plant, const RunFigures& f, const RunFigures& ol) {
    Verdict v;
    auto miss = [&](const std::string& why) {
        if (v.pass) v.why = why;
        v.pass = false;
    };
    if (system == SystemKind::Spring) {
        if (plant == "matched") {
            v.applies = true;
            if (f.rmse_mm > 0.015) miss(fmt("RMSE %.4f > 0.015 mm", f.rmse_mm, 0));
            if (f.max_mm > 0.10) miss(fmt("max %.3f > 0.10 mm", f.max_mm, 0));
        } else if (plant == "h0.9" || plant == "h1.3" || plant == "cv0.9" || plant == "T+5" || plant == "rs0.2") {
            v.applies = true;
            if (f.rmse_mm > 0.025) miss(fmt("RMSE %.4f > 0.025 mm", f.rmse_mm, 0));
            if (f.max_mm > 0.20) miss(fmt("max %.3f > 0.20 mm", f.max_mm, 0));
            if (ol.rmse_mm > 0.05 && f.rmse_mm > ol.rmse_mm / 5.0)
                miss(fmt("RMSE %.4f > 1/5 of the open loop's %.4f mm", f.rmse_mm, ol.rmse_mm));
        } else if (plant == "combined") {
            v.applies = true;
            if (f.max_mm > 0.25) miss(fmt("max %.3f > 0.25 mm", f.max_mm, 0));
        } else if (plant == "ks1.05") {
            v.applies = true;
            if (f.rmse_mm > ol.rmse_mm) miss(fmt("RMSE %.4f > the open loop's %.4f mm", f.rmse_mm, ol.rmse_mm));
        }
    } else {
        if (plant == "matched") {
            v.applies = true;
            if (f.rmse_mm > 0.15) miss(fmt("RMSE %.4f > 0.15 mm", f.rmse_mm, 0));
            if (f.rmse_mm > ol.rmse_mm + 0.02)
                miss(fmt("RMSE %.4f > the open loop's %.4f + 0.02 mm", f.rmse_mm, ol.rmse_mm));
        } else if (plant == "h0.9" || plant == "h1.3" || plant == "T+5") {
            v.applies = true;
            if (f.rmse_mm > ol.rmse_mm / 3.0)
                miss(fmt("RMSE %.4f > 1/3 of the open loop's %.4f mm", f.rmse_mm, ol.rmse_mm));
        }
    }
    if (f.cover2 < 0.80) miss(fmt("truth inside ±2σ on %.3f < 0.80 of the samples", f.cover2, 0));
    return v;
}

std::string pooledBandVerdict(double cover1, double cover2) {
    if (!(cover1 >= 0.60 && cover1 <= 0.80))
        return fmt("pooled ±1σ coverage %.3f outside [0.60, 0.80]", cover1, 0);
    if (!(cover2 >= 0.90 && cover2 <= 0.98))
        return fmt("pooled ±2σ coverage %.3f outside [0.90, 0.98]", cover2, 0);
    return {};
}

} // namespace sma::analysis
