#pragma once
// The "truth": integrates the coupled wire model (sma_model.h) for a voltage input.
// Each output interval is split into sub-steps of at most maxSubstep_s; each sub-step is
// one classical RK4 step of (T, sigma) with the zone status and segment memory frozen at
// its start (2.7.2: the status is judged at the current point), followed by the closed-
// form fractions. The rates are continuous at zone entry and exit (sin(pi Z) = 0 there),
// so a frozen status costs O(h^2) per switch. Convergence: halving the default 1 ms
// sub-step changes sigma_max by ~1e-6 relative on thesis-full (tests/core/plant_*).
#include <vector>

#include "model/sma_model.h"

namespace sma {

struct PlantSample {
    double t_s = 0;
    double V = 0;                 // voltage across the wire terminals
    double T = 0, sigma = 0;      // °C, MPa
    double xi = 0, xiS = 0;
    double strain = 0;
    double R_ohm = 0;             // at the terminals: wire + series resistance
    double delta_mm = 0;          // displacement from the start (laser zeroed at t = 0, Eq. 4.1)
    double C_MPa = 0;             // constitutive invariant (should stay constant)
    double P_W = 0;               // net heating power
    Transformation status = Transformation::Passive;
};

class PlantSimulator {
public:
    // The most sub-steps one advance() takes (advance() throws std::invalid_argument beyond):
    // 10 s at 1 µs, a few seconds of work.
    static constexpr double kMaxSubsteps = 1e7;
    // adjust: the wire as a departure from the model's set (the form an estimator learns);
    // the identity for a plant that is its set. Used to check that the two forms agree.
    explicit PlantSimulator(SmaModel model, double maxSubstep_s = 1e-3, const ModelAdjust& adjust = {});

    void reset();                                  // back to the parameter set's initial state
    void setState(const WireState& s) { s_ = s; }
    const WireState& state() const { return s_; }
    const SmaModel& model() const { return model_; }
    double time() const { return t_; }
    double maxSubstep() const { return maxSubstep_s_; }

    // Advances by dt with the voltage interpolated linearly from V0 to V1 over the interval
    // (V0 == V1: zero-order hold, what a DAQ output does between updates). No allocation.
    void advance(double dt, double V0, double V1);
    void advance(double dt, double V) { advance(dt, V, V); }
    PlantSample sample() const;

private:
    void substep(double h, double Va, double Vb);
    SmaModel model_;
    ModelAdjust adj_;
    WireState s_;
    double t_ = 0;
    double maxSubstep_s_;
    double lastV_ = 0;
    double delta0_ = 0;
};

// Convenience: samples every dt_out from t = 0 to duration (inclusive) for a voltage
// function V(t), already clamped by the caller.
template <class VFn>
std::vector<PlantSample> simulatePlant(PlantSimulator& sim, VFn&& V, double duration_s, double dt_out_s) {
    std::vector<PlantSample> out;
    const auto n = static_cast<long long>(duration_s / dt_out_s + 1e-9);
    out.reserve(static_cast<size_t>(n) + 1);
    sim.reset();
    double v0 = V(0.0);
    sim.advance(0.0, v0);
    out.push_back(sim.sample());
    for (long long k = 1; k <= n; ++k) {
        const double t1 = k * dt_out_s;
        const double v1 = V(t1);
        sim.advance(t1 - sim.time(), v0, v1);
        out.push_back(sim.sample());
        v0 = v1;
    }
    return out;
}

} // namespace sma
