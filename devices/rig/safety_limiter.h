#pragma once
// The rig file's limits, applied to every heating set-point before it reaches
// a device: the voltage limit, the current limit (with the latest measured
// resistance, or the configured worst case before one is known), and a latch on
// the rig's own wire-temperature estimate. Pure logic, so each rule is tested
// on its own; the rig reports every clamp.
#include <string>

#include "devices/rig/rig_config.h"

namespace sma::dev {

struct LimitDecision {
    double V_V = 0.0;      // what may be applied
    bool clamped = false;
    std::string reason;    // which limit, with numbers, when clamped
};

class SafetyLimiter {
public:
    explicit SafetyLimiter(const LimitsConfig& l, double R0_ohm);

    // Updates the temperature estimate with one measured sample (dt since the last one).
    // C dT/dt = P − G (T − T_amb), P = V_SMA · (V_T − V_SMA) / R0, integrated exactly
    // for P held over dt, so any dt is stable.
    void observe(double dt_s, double V_T_V, double V_sma_V, double R_meas_ohm);
    LimitDecision limit(double requested_V) const;

    double temperatureEstimate_C() const { return T_C_; }
    bool overTemperature() const { return hot_; }
    void reset(); // back to ambient (a new run after the wire had time to cool)

private:
    LimitsConfig l_;
    double R0_ohm_;
    double T_C_;
    double lastR_ohm_ = 0.0; // 0: none measured yet
    bool hot_ = false;
};

} // namespace sma::dev
