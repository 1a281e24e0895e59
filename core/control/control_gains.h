#pragma once
// The displacement controller's tuning (docs/control.md): PID gains on the displacement error
// in volts per mm, the derivative filter, the anti-windup tracking time, the weight of the
// steady-state feed-forward and the health limits under which the loop falls back to 0 V.
// A gains file is this value as JSON (`smasense-cli calibrate control` writes one).
#include <string>

#include "json/json_value.h"

namespace sma::ctrl {

struct ControlGains {
    // Defaults: between the two `calibrate control` results on the spring (seeds 1-2; docs/control.md).
    double Kp_V_per_mm = 6.0;     // proportional gain
    double Ki_V_per_mm_s = 0.5;   // integral gain
    double Kd_V_s_per_mm = 0.1;   // derivative gain (on the measured displacement, no set-point kick)
    double derivativeTau_s = 0.1; // first-order filter on the derivative
    double trackingTau_s = 0.5;   // back-calculation anti-windup: the integrator follows the clamp in Tt
    double feedForward = 1.0;     // 0..1: weight of the steady-state inverse u_ff(delta_ref)
    // The set-point is followed at most this fast (0: at once): a heat-only actuator with
    // hysteresis cannot take back an overshoot quickly, so it approaches a new level on a ramp
    // (the sine's 0.31 mm/s passes unchanged).
    double referenceRate_mm_per_s = 0.5;
    // The feed-forward moves from one hysteresis branch to the other over this much travel of the
    // set-point after a reversal (0: at once, as before). A wire reversed inside its hysteresis
    // does not move until it has crossed the gap, so the other outer branch at once drives it
    // past the set-point (docs/control.md, "The controller"; decision 54).
    double branchBlend_mm = 0.0;
    // 0..1: how much of what the feedback estimator has learned about the wire (its heat-loss
    // scale h_scale and transformation shift dTtr_C) the feed-forward takes (0: the set's
    // steady state alone, as before). The learned values reach it through a first-order filter
    // of feedForwardAdaptTau_s, so a parameter still moving fast does not kick the voltage.
    // Feedback none (the open loop) never adapts (docs/control.md, "Adaptive feed-forward").
    double feedForwardAdapt = 0.0;
    double feedForwardAdaptTau_s = 5.0;
    // Holding a level (feedback from an estimate only; docs/control.md, "Holding a level"): once
    // the set-point has stood for holdAfter_s (0: never, the default) and the estimate's 1 s mean
    // is within holdEnter_mm of it, the loop holds the voltage it has been applying, and resumes
    // the PID when the set-point moves or when that mean leaves the set-point by more than
    // holdBand_sd of the estimate's own sd. On a held level the estimate's drift is a change of
    // its mind about the same wire, not a move of the wire (decision 81).
    double holdAfter_s = 0.0;
    double holdEnter_mm = 0.01;
    double holdBand_sd = 2.0;
    double bandLimit_mm = 1.0;    // health: the 2 sigma band (4 delta_sd) wider than this falls back to 0 V
    double unhealthyFor_s = 2.0;  // health: NIS "high" or the band too wide for longer than this
    // health: the NIS window mean (200 samples) counted as "high" above this; 0: the session NIS
    // monitor's two-sided 95 % bound (1.21). 2 by default: healthy runs of the selfsense mixture
    // (open and closed loop, spring and beam, seeds 1-5) held window means up to 1.58 for 2 s,
    // so the 95 % bound would fall back on 104 of 360 runs (the beam on 9 of 12 selfsense rows);
    // a model that does not fit gives several times 1 (docs/decisions.md, "The control health
    // rule's NIS limit").
    double nisLimit = 2.0;

    json::Value toJson() const;
    // Throws std::invalid_argument naming the field and the value ("gains.Kp_V_per_mm: ...").
    static ControlGains fromJson(const json::Value& v, const std::string& where = "gains");
    // Every problem, each naming the field; empty when usable.
    std::vector<std::string> problems() const;
};

// Reads a gains file; errors name the file and the field.
ControlGains loadGains(const std::string& path);
void saveGains(const std::string& path, const ControlGains& g);

} // namespace sma::ctrl
