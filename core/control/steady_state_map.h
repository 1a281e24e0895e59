#pragma once
// The model's steady-state inverse, for the controller's feed-forward and the reachable stroke.
// A wire held at a constant voltage settles where Joule heating balances convection
// (2.39-2.41 with dT/dt = 0); the displacement it then shows depends on the way it came
// (the hysteresis of 2.6): the heating branch from the cold, martensitic start, and the cooling
// branch back from the hottest allowed state. Both come from the parameter set's own model
// (sma_model.h), driven through a quasi-static ramp (0.03 V/s, fifty times slower than the
// wire's thermal time constant, so the table is the steady state to ~0.02 V) up to the highest
// voltage whose steady state stays under the temperature limit and back to 0 V.
#include <vector>

#include "model/sma_model.h"

namespace sma::ctrl {

struct SteadyStateOptions {
    double maxVoltage_V = 10.0;  // across the wire: the most the rig can give
    double maxTemperature_C = 150.0;  // the rig's over-temperature limit
    double ramp_V_per_s = 0.03;
    double substep_s = 2e-3;
};

class SteadyStateMap {
public:
    SteadyStateMap(const SmaModel& model, const SteadyStateOptions& o = {});

    // The steady voltage across the wire for delta (mm from the start) approached from below
    // (heating, rising) or from above (cooling). Clamped to the table's range.
    double voltageFor(double delta_mm, bool rising) const;
    // The same for a wire whose convection is hScale times the set's and whose transformation
    // temperatures are dTtr_C higher (what an estimator has learned, ModelAdjust's a_h and
    // dTtr): a common shift of As, Af, Ms, Mf moves the phase diagram (2.6) along T, so the
    // steady state that shows delta is dTtr_C hotter; at a steady state the Joule heat V^2/R_w
    // equals the loss L(T) (2.39 with dT/dt = 0), and R_w at delta is the set's (the same
    // fractions), so V = V_set sqrt(hScale L(T_set + dTtr) / L(T_set)). L(T) is the heating
    // branch's own (T, V^2/R_w) table: at a steady state the loss depends on T alone.
    double voltageFor(double delta_mm, bool rising, double hScale, double dTtr_C) const;
    // The loss at T (W): the heating branch's Joule heat at the steady state of temperature T;
    // beyond the table proportional to T - T_amb from its hottest point.
    double steadyLoss_W(double T_C) const;
    // The displacement of the steady state at V on each branch.
    double displacementAt(double V, bool rising) const;
    // The largest steady displacement within the limits (the top of the heating branch).
    double stroke_mm() const { return stroke_mm_; }
    double topVoltage_V() const { return topV_; }

private:
    struct Branch {
        std::vector<double> V, delta;  // V ascending, delta non-decreasing
        std::vector<double> T;         // the steady temperature at each V
    };
    static double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at);
    Branch heating_, cooling_;
    // L(T): T ascending (the heating branch's running maximum), the Joule heat V^2/R_w there.
    std::vector<double> lossT_, lossJ_;
    double Tamb_ = 0.0;
    double stroke_mm_ = 0.0, topV_ = 0.0;
};

} // namespace sma::ctrl
