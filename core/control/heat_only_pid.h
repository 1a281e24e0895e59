#pragma once
// The displacement controller: a PID on the displacement error with the steady-state
// feed-forward added, for an actuator that can only be heated (docs/control.md).
//   u = clamp(u_ff + Kp e + I + D, 0, u_max),  e = delta_ref - delta
//   dI/dt = Ki e + (u - u_unclamped) / Tt       (back-calculation anti-windup, Astrom & Hagglund 3.5)
//   tau_d dD/dt = -Kd d(delta)/dt - D           (derivative on the measurement, first-order filter)
// The wire cools only by convection, so u = 0 is the strongest "down" the controller has: the
// lower clamp is as real as the upper one and the integrator is held at both. u_max is what
// the rig allows now (its voltage, current and temperature limits, across the wire), so the
// integrator never winds up against a limit the rig applies. No allocation, no Qt.
#include "control/control_gains.h"

namespace sma::ctrl {

class HeatOnlyPid {
public:
    explicit HeatOnlyPid(const ControlGains& g) : g_(g) {}
    void reset();
    // One sample: dt since the last one (the first gives no derivative), the set-point, the
    // feedback, the feed-forward voltage and the ceiling. Returns the voltage in [0, uMax_V].
    double update(double dt_s, double delta_ref_mm, double delta_mm, double uff_V, double uMax_V);
    // The loop does not act (held, fallen back): the integrator keeps what it had.
    void freeze() { primed_ = false; }
    // The loop holds the voltage uHold_V on a level (ClosedLoop, "holding"): the derivative
    // follows the feedback as in update() and the integrator takes whatever makes the PID's
    // output uHold_V now, so that update() resumes from the held voltage without a jump.
    void follow(double dt_s, double delta_ref_mm, double delta_mm, double uff_V, double uHold_V, double uMax_V);

    double integral_V() const { return I_; }
    const ControlGains& gains() const { return g_; }

private:
    // The filtered derivative on the feedback (no set-point kick); true when dt was a step.
    bool advanceDerivative(double dt_s, double delta_mm);
    ControlGains g_;
    double I_ = 0.0, D_ = 0.0;
    double lastDelta_ = 0.0;
    bool primed_ = false;
};

} // namespace sma::ctrl
