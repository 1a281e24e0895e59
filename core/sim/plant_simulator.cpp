#include "sim/plant_simulator.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sma {

PlantSimulator::PlantSimulator(SmaModel model, double maxSubstep_s, const ModelAdjust& adjust)
    : model_(std::move(model)), adj_(adjust), maxSubstep_s_(maxSubstep_s > 0 ? maxSubstep_s : 1e-3) {
    reset();
}

void PlantSimulator::reset() {
    s_ = model_.initialState();
    t_ = 0;
    lastV_ = 0;
    delta0_ = model_.displacementAbs(s_.sigma, adj_);
}

void PlantSimulator::substep(double h, double Va, double Vb) {
    model_.beginStep(s_, Va, adj_);
    const Transformation st = s_.status;
    const PhaseMemory mem = s_.mem;
    const double Vm = 0.5 * (Va + Vb);
    const double T0 = s_.T, S0 = s_.sigma;
    const ModelRates k1 = model_.rates(T0, S0, st, mem, Va, adj_);
    const ModelRates k2 = model_.rates(T0 + 0.5 * h * k1.dT, S0 + 0.5 * h * k1.dsigma, st, mem, Vm, adj_);
    const ModelRates k3 = model_.rates(T0 + 0.5 * h * k2.dT, S0 + 0.5 * h * k2.dsigma, st, mem, Vm, adj_);
    const ModelRates k4 = model_.rates(T0 + h * k3.dT, S0 + h * k3.dsigma, st, mem, Vb, adj_);
    s_.T = T0 + h / 6.0 * (k1.dT + 2 * k2.dT + 2 * k3.dT + k4.dT);
    s_.sigma = S0 + h / 6.0 * (k1.dsigma + 2 * k2.dsigma + 2 * k3.dsigma + k4.dsigma);
    model_.commitFractions(s_, adj_);
}

void PlantSimulator::advance(double dt, double V0, double V1) {
    lastV_ = V1;
    if (!(dt > 0)) return;
    // Checked before the conversion to int: a step of 1e7 s (a gap in a recording) would need
    // more sub-steps than an int holds, and hours to take them.
    const double nd = std::ceil(dt / maxSubstep_s_ - 1e-9);
    if (!(nd <= kMaxSubsteps))
        throw std::invalid_argument("plant simulator: a step of " + std::to_string(dt) + " s would take " +
                                    std::to_string(nd) + " sub-steps of " + std::to_string(maxSubstep_s_) + " s (at most " +
                                    std::to_string(kMaxSubsteps) + ")");
    const int n = std::max(1, static_cast<int>(nd));
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
        const double a = V0 + (V1 - V0) * (double(i) / n);
        const double b = V0 + (V1 - V0) * (double(i + 1) / n);
        substep(h, a, b);
    }
    t_ += dt;
}

PlantSample PlantSimulator::sample() const {
    PlantSample p;
    p.t_s = t_;
    p.V = lastV_;
    p.T = s_.T;
    p.sigma = s_.sigma;
    p.xi = s_.xi;
    p.xiS = s_.xiS;
    p.strain = model_.strain(s_.sigma, adj_);
    p.R_ohm = model_.measuredResistance(s_, adj_);
    p.delta_mm = model_.displacementAbs(s_.sigma, adj_) - delta0_;
    p.C_MPa = model_.invariantC(s_.T, s_.sigma, s_.xi, s_.xiS, adj_);
    const double Rw = p.R_ohm - model_.seriesResistance(adj_);
    p.P_W = model_.netPower(s_.T, Rw, lastV_, adj_);
    p.status = s_.status;
    return p;
}

} // namespace sma
