#include "devices/rig/safety_limiter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sma::dev {

SafetyLimiter::SafetyLimiter(const LimitsConfig& l, double R0_ohm)
    : l_(l), R0_ohm_(R0_ohm), T_C_(l.thermal.ambient_C) {}

void SafetyLimiter::reset() {
    T_C_ = l_.thermal.ambient_C;
    hot_ = false;
    lastR_ohm_ = 0.0;
}

void SafetyLimiter::observe(double dt_s, double V_T_V, double V_sma_V, double R_meas_ohm) {
    if (std::isfinite(R_meas_ohm) && R_meas_ohm > 0) lastR_ohm_ = R_meas_ohm;
    double P_W = V_sma_V * (V_T_V - V_sma_V) / R0_ohm_;
    if (!std::isfinite(P_W) || P_W < 0) P_W = 0;
    if (dt_s > 0 && std::isfinite(dt_s)) {
        const auto& th = l_.thermal;
        const double Tinf = th.ambient_C + P_W / th.conductance_W_per_K; // steady state for this power
        const double tau = th.heatCapacity_J_per_K / th.conductance_W_per_K;
        T_C_ = Tinf + (T_C_ - Tinf) * std::exp(-dt_s / tau);
    }
    if (T_C_ >= l_.maxWireTemperature_C) hot_ = true;
    else if (T_C_ < l_.maxWireTemperature_C - l_.thermal.hysteresis_C) hot_ = false;
}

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
                      T_C_, l_.maxWireTemperature_C);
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
    return d;
}

} // namespace sma::dev
