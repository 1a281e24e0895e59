#pragma once
// Closed-loop displacement control, one sample at a time (docs/control.md): the feedback
// estimator (its own instance, so the loop does not depend on the thread that records the
// session's filter), the health rule, the set-point profile, the steady-state feed-forward,
// the heat-only PID and, with an estimate as feedback, the hold of a level reached
// (gains.holdAfter_s, decision 81). The rig runs it where the samples arrive (devices/rig/rig_processor.h, on
// the DAQ's I/O thread) and applies the voltage of each block's last sample; tests and
// `smasense-cli calibrate control` run it against the plant simulator (closed_loop_simulation.h).
// Voltages are across the wire terminals (the model's u).
#include <memory>
#include <string>

#include "control/control_gains.h"
#include "control/control_health.h"
#include "control/heat_only_pid.h"
#include "control/steady_state_map.h"
#include "estimators/estimator.h"
#include "waveform/waveform.h"

namespace sma::ctrl {

// --feedback: an estimator's displacement (selfsense by default), the laser, or none (the
// feed-forward alone: the open loop).
enum class Feedback { Estimate, Laser, None };

// The recording's ctrl_mode column (docs/recording-format.md).
enum class ControlMode { Closed = 1, OpenLoop = 2, Fallback = 3, Held = 4, Ended = 5 };
const char* toString(ControlMode m);

struct ControlInput {
    double t_s = 0;
    double V_sma_V = 0;       // measured across the wire (drives the estimator's heat balance)
    double R_meas_ohm = 0;    // NaN: no measurement
    double R_var_ohm2 = NAN;
    double delta_meas_mm = 0; // the laser
};

struct ControlOutput {
    double delta_ref_mm = 0;
    double u_V = 0;           // across the wire
    ControlMode mode = ControlMode::Closed;
    double delta_fb_mm = NAN; // the feedback used (estimate or laser); NaN for none
};

class ClosedLoop {
public:
    // setpoint: delta_ref(t) in mm (SetpointProfile::resolve); estimator: the feedback filter
    // (required for Feedback::Estimate, ignored otherwise).
    ClosedLoop(Waveform setpoint_mm, std::shared_ptr<const SteadyStateMap> map, const ControlGains& gains,
               Feedback feedback, std::unique_ptr<est::Estimator> estimator = {});

    void reset();
    // One sample at program time programT_s; uMax_V: the most the rig allows now across the
    // wire; held: the program is paused (0 V, nothing integrates).
    const ControlOutput& step(const ControlInput& in, double programT_s, double uMax_V, bool held = false);
    const ControlOutput& last() const { return out_; }
    // The fallback's text, once (empty otherwise): the rig reports it as an event.
    std::string takeEvent();
    bool fallenBack() const { return fallback_; }
    Feedback feedback() const { return feedback_; }
    const Waveform& setpoint() const { return setpoint_; }
    const est::Estimate* estimate() const { return haveEstimate_ ? estimate_ : nullptr; }
    // The heat-loss scale and transformation shift the feed-forward is using now ((1, 0): none).
    double feedForwardHScale() const;
    double feedForwardDTtr_C() const;

private:
    double feedForward(double t_s, double ref_mm);
    // The learned wire the feed-forward uses (gains.feedForwardAdapt): the estimate's h_scale and
    // dTtr_C through the first-order filter, weighted; (1, 0) without an estimator that learns them.
    void adaptFeedForward(double dt_s);
    double filteredReference(double ref_mm, double dt_s);
    // Whether the loop holds its voltage on this level now (gains.holdAfter_s; in the .cpp).
    bool holdLevel(double dt_s, double ref_mm);
    Waveform setpoint_;
    std::shared_ptr<const SteadyStateMap> map_;
    ControlGains gains_;
    Feedback feedback_;
    std::unique_ptr<est::Estimator> est_;
    HeatOnlyPid pid_;
    ControlHealth health_;
    ControlOutput out_;
    const est::Estimate* estimate_ = nullptr;
    bool haveEstimate_ = false;
    bool fallback_ = false;
    bool rising_ = true;
    // The feed-forward's weight on the cooling branch (0 heating, 1 cooling), and where the
    // set-point last reversed (its filtered value and the weight then).
    double coolingWeight_ = 0.0, reversalWeight_ = 0.0, reversalRef_mm_ = NAN;
    double refF_ = NAN;  // the filtered set-point
    double lastT_ = NAN;
    double standing_s_ = 0.0, lastRef_ = NAN;  // how long the set-point has stood (the filtered one on it)
    // Holding a level: on now, done for this level, the held voltage, the 0.5 s mean of the
    // commanded voltage and the 1 s mean of the loop's error.
    bool holding_ = false, holdSpent_ = false;
    double uHold_ = 0.0, uAvg_ = NAN, eAvg_ = NAN;
    // Where h_scale and dTtr_C sit in the estimator's params (-1: it does not learn them), and
    // their filtered values (NaN until the first estimate).
    int hIndex_ = -1, dTIndex_ = -1;
    double hScaleF_ = NAN, dTtrF_ = NAN;
    std::string event_;
};

} // namespace sma::ctrl
