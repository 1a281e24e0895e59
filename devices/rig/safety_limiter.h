#pragma once
// The rig file's limits, applied to every heating set-point before it reaches
// a device: the voltage limit, the current limit (with the latest measured
// resistance, or the configured worst case before one is known), and a latch on
// the rig's own wire-temperature estimate. Pure logic, so each rule is tested
// on its own; the rig reports every clamp.
#include <string>

#include "devices/rig/rig_config.h"
#include "model/sma_model.h"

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
    // With a WireThermalModel (rig_config.h), G = h(T) A_surf is taken at the current T.
    void observe(double dt_s, double V_T_V, double V_sma_V, double R_meas_ohm);
    // The running filter's upper temperature bound (T + 2σ): the interlock acts on the higher
    // of it and its own estimate. NaN clears it.
    void setFilterUpperBound(double T_C);
    // The voltage, current and temperature limits. With the temperature: 0 V while latched, and
    // otherwise at most the power that keeps the estimate under the limit until the next
    // decision (setHorizon), so a wire that heats by 20 °C per block at full voltage is held at
    // the limit instead of overshooting it by a block's worth.
    LimitDecision limit(double requested_V) const;
    // Time until the next set-point decision (a device block, 50 ms at 100 Hz / 5 samples).
    void setHorizon(double s) { horizon_s_ = s > 0 && s < 10 ? s : horizon_s_; }

    // The higher of the rig's own estimate and the filter's upper bound.
    double temperatureEstimate_C() const { return filterUpper_C_ > T_C_ ? filterUpper_C_ : T_C_; }
    double ownEstimate_C() const { return T_C_; }
    bool overTemperature() const { return hot_; }
    void reset(); // back to ambient (a new run after the wire had time to cool)

private:
    LimitsConfig l_;
    double R0_ohm_;
    double T_C_;
    double lastR_ohm_ = 0.0; // 0: none measured yet
    double filterUpper_C_ = -1e300;
    double horizon_s_ = 0.05;
    double heatCapacity_J_per_K() const;
    double conductance_W_per_K(double T_C) const;  // G(T) = h(T) A_surf, or the fixed G
    double ambient_C() const;
    bool hot_ = false;
    void updateLatch();
};

// The interlock's heat balance for a parameter set on a bias system (the wire the session
// estimates): V_m and A_surf from the system's wire length and the set's diameter.
WireThermalModel wireThermalModel(const MaterialParams& p, SystemKind system);

} // namespace sma::dev
