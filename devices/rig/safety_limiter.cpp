#include "devices/rig/safety_limiter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sma::dev {

SafetyLimiter::SafetyLimiter(const LimitsConfig& l, double R0_ohm)
    : l_(l), R0_ohm_(R0_ohm), T_C_(l.thermal.ambient_C) {}

void SafetyLimiter::reset() {
    T_C_ = l_.thermal.wire ? l_.thermal.wire->ambient_C : l_.thermal.ambient_C;
    hot_ = false;
    lastR_ohm_ = 0.0;
    filterUpper_C_ = -1e300;
}

void SafetyLimiter::setFilterUpperBound(double T_C) {
    filterUpper_C_ = std::isfinite(T_C) ? T_C : -1e300;
    updateLatch();
}

void SafetyLimiter::updateLatch() {
    const double T = temperatureEstimate_C();
    if (T >= l_.maxWireTemperature_C) hot_ = true;
    else if (T < l_.maxWireTemperature_C - l_.thermal.hysteresis_C) hot_ = false;
}

WireThermalModel wireThermalModel(const MaterialParams& p, SystemKind system) {
    const SmaModel model(p, system);
    WireThermalModel w;
    w.heatCapacity_J_per_K = std::min(p.material.Cva, p.material.Cvm) * p.cvScale * model.volume_mm3();
    w.surface_mm2 = model.surface_mm2();
    w.convection = model.heat().params();
    w.ambient_C = model.heat().ambient();
    return w;
}

void SafetyLimiter::observe(double dt_s, double V_T_V, double V_sma_V, double R_meas_ohm) {
    if (std::isfinite(R_meas_ohm) && R_meas_ohm > 0) lastR_ohm_ = R_meas_ohm;
    double P_W = V_sma_V * (V_T_V - V_sma_V) / R0_ohm_;
    if (!std::isfinite(P_W) || P_W < 0) P_W = 0;
    if (dt_s > 0 && std::isfinite(dt_s)) {
        const double C = heatCapacity_J_per_K(), G = conductance_W_per_K(T_C_);
        const double Tinf = ambient_C() + P_W / G; // steady state for this power
        T_C_ = Tinf + (T_C_ - Tinf) * std::exp(-dt_s * G / C);
    }
    updateLatch();
}

double SafetyLimiter::heatCapacity_J_per_K() const {
    return l_.thermal.wire ? l_.thermal.wire->heatCapacity_J_per_K : l_.thermal.heatCapacity_J_per_K;
}

double SafetyLimiter::conductance_W_per_K(double T_C) const {
    if (!l_.thermal.wire) return l_.thermal.conductance_W_per_K;
    // The set's h at the current temperature, its lower (cooling) set where it has two (4.3):
    // the smaller loss errs hot. Latent heat is left out, which errs hot too (the reverse
    // transformation absorbs heat while the wire heats).
    const HeatTransfer h(l_.thermal.wire->convection, l_.thermal.wire->ambient_C);
    return std::max(1e-6, h.h(T_C, false) * l_.thermal.wire->surface_mm2);
}

double SafetyLimiter::ambient_C() const { return l_.thermal.wire ? l_.thermal.wire->ambient_C : l_.thermal.ambient_C; }

LimitDecision SafetyLimiter::limit(double requested_V) const {
    LimitDecision d;
    char buf[160];
    if (!std::isfinite(requested_V) || requested_V < 0) {
        d.V_V = 0;
        d.clamped = requested_V != 0;
        if (d.clamped) d.reason = "invalid or negative set-point: 0 V";
        return d;
    }
    d.V_V = requested_V;
    if (hot_) {
        std::snprintf(buf, sizeof buf, "estimated wire temperature %.1f °C reached the %.1f °C limit: 0 V",
                      temperatureEstimate_C(), l_.maxWireTemperature_C);
        return {0.0, requested_V > 0, requested_V > 0 ? buf : ""};
    }
    if (d.V_V > l_.maxVoltage_V) {
        std::snprintf(buf, sizeof buf, "%.3f V exceeds the %.3f V limit", requested_V, l_.maxVoltage_V);
        d.V_V = l_.maxVoltage_V;
        d.clamped = true;
        d.reason = buf;
    }
    // I = V / (R_wire + R0) through the series circuit.
    const double R = lastR_ohm_ > 0 ? lastR_ohm_ : l_.minWireResistance_ohm;
    const double vForCurrent = l_.maxCurrent_A * (R + R0_ohm_);
    if (d.V_V > vForCurrent) {
        std::snprintf(buf, sizeof buf, "%.3f V would drive %.3f A through %.2f Ω + R0, above the %.3f A limit",
                      requested_V, requested_V / (R + R0_ohm_), R, l_.maxCurrent_A);
        d.V_V = vForCurrent;
        d.clamped = true;
        d.reason = buf;
    }
    // Temperature headroom: the wire may take the power that brings the estimate to the limit
    // at the next decision, C (T_max - T) / horizon + G (T - T_amb) (the lumped 2.39 over one
    // horizon), and no more: P = V_wire^2 / R with V_wire = V R / (R + R0) (4.2).
    const double T = temperatureEstimate_C();
    // It aims a little under the limit, so that the latch above only acts on what the model misses.
    const double target_C = l_.maxWireTemperature_C - std::min(1.0, 0.5 * l_.thermal.hysteresis_C);
    const double Pmax_W = heatCapacity_J_per_K() * (target_C - T) / horizon_s_ +
                          conductance_W_per_K(T) * (T - ambient_C());
    const double vForTemperature = Pmax_W > 0 ? std::sqrt(Pmax_W * R) * (R + R0_ohm_) / R : 0.0;
    if (d.V_V > vForTemperature) {
        // One text for the whole stretch, so the session logs it once, not at every block.
        std::snprintf(buf, sizeof buf, "heating held back to keep the estimated wire temperature under the %.1f °C limit",
                      l_.maxWireTemperature_C);
        d.V_V = vForTemperature;
        d.clamped = true;
        d.reason = buf;
    }
    return d;
}

} // namespace sma::dev
