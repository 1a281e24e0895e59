#include "control/steady_state_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/plant_simulator.h"

namespace sma::ctrl {

namespace {
// Samples every 0.02 V of a ramp from V0 to V1 (either way); stops early when stop(sample) says so.
template <class Stop>
void ramp(PlantSimulator& sim, double V0, double V1, const SteadyStateOptions& o, std::vector<double>& Vs,
          std::vector<double>& ds, std::vector<double>& Ts, std::vector<double>& Rs, Stop&& stop) {
    const double dV = V1 > V0 ? 0.02 : -0.02;
    const double dt = std::abs(dV) / o.ramp_V_per_s;
    const int n = int(std::round((V1 - V0) / dV));
    for (int k = 0; k <= n; ++k) {
        const double V = V0 + k * dV;
        if (k > 0) sim.advance(dt, V - dV, V);
        const PlantSample s = sim.sample();
        if (stop(s)) return;
        Vs.push_back(V);
        ds.push_back(s.delta_mm);
        Ts.push_back(s.T);
        Rs.push_back(s.R_ohm);
    }
}
} // namespace

SteadyStateMap::SteadyStateMap(const SmaModel& model, const SteadyStateOptions& o) {
    if (!(o.maxVoltage_V > 0.05) || !(o.ramp_V_per_s > 0) || !(o.substep_s > 0))
        throw std::invalid_argument("steady-state map: the voltage range and ramp must be positive");
    PlantSimulator sim(model, o.substep_s);
    sim.reset();
    sim.advance(0.0, 0.0);
    // Stop where the wire would pass the temperature limit: 5 °C of margin for the thermal lag
    // and the rig's conservative estimate.
    const double Tstop = o.maxTemperature_C - 5.0;
    std::vector<double> Rh;
    ramp(sim, 0.0, o.maxVoltage_V, o, heating_.V, heating_.delta, heating_.T, Rh,
         [&](const PlantSample& s) { return s.T > Tstop; });
    if (heating_.V.size() < 2) throw std::invalid_argument("steady-state map: the wire is too hot at 0.02 V");
    topV_ = heating_.V.back();
    std::vector<double> Vc, dc, Tc, Rc;
    ramp(sim, topV_, 0.0, o, Vc, dc, Tc, Rc, [](const PlantSample&) { return false; });
    cooling_.V.assign(Vc.rbegin(), Vc.rend());
    cooling_.delta.assign(dc.rbegin(), dc.rend());
    cooling_.T.assign(Tc.rbegin(), Tc.rend());
    // L(T) from the heating branch: its steady temperatures rise with V (the running maximum
    // removes the ramp's ripple); the wire's own resistance is the terminals' less the series.
    Tamb_ = heating_.T.front();
    const double Rser = model.seriesResistance();
    for (std::size_t i = 1; i < heating_.V.size(); ++i) {
        const double Rw = Rh[i] - Rser;
        if (!(Rw > 0) || !(heating_.T[i] > Tamb_ + 0.05)) continue;
        if (!lossT_.empty() && !(heating_.T[i] > lossT_.back())) continue;
        lossT_.push_back(heating_.T[i]);
        lossJ_.push_back(heating_.V[i] * heating_.V[i] / Rw);
    }
    // Monotone by construction of a steady state; the running maximum removes the ramp's ripple
    // so the inverse is a function.
    for (Branch* b : {&heating_, &cooling_})
        for (std::size_t i = 1; i < b->delta.size(); ++i) b->delta[i] = std::max(b->delta[i], b->delta[i - 1]);
    stroke_mm_ = heating_.delta.back();
}

double SteadyStateMap::interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
    if (at <= x.front()) return y.front();
    if (at >= x.back()) return y.back();
    // The first x >= at (x non-decreasing); flat stretches give their lowest point.
    const auto it = std::lower_bound(x.begin(), x.end(), at);
    const std::size_t i = std::size_t(it - x.begin());
    const double x0 = x[i - 1], x1 = x[i];
    const double w = x1 > x0 ? (at - x0) / (x1 - x0) : 1.0;
    return y[i - 1] + w * (y[i] - y[i - 1]);
}

double SteadyStateMap::voltageFor(double delta_mm, bool rising) const {
    const Branch& b = rising ? heating_ : cooling_;
    if (!std::isfinite(delta_mm)) return 0.0;
    return interpolate(b.delta, b.V, delta_mm);
}

double SteadyStateMap::steadyLoss_W(double T_C) const {
    if (lossT_.size() < 2 || !std::isfinite(T_C)) return NAN;
    if (T_C <= Tamb_) return 0.0;
    if (T_C >= lossT_.back()) return lossJ_.back() * (T_C - Tamb_) / (lossT_.back() - Tamb_);
    if (T_C <= lossT_.front()) return lossJ_.front() * (T_C - Tamb_) / (lossT_.front() - Tamb_);
    return interpolate(lossT_, lossJ_, T_C);
}

double SteadyStateMap::voltageFor(double delta_mm, bool rising, double hScale, double dTtr_C) const {
    const double V = voltageFor(delta_mm, rising);
    if (hScale == 1.0 && dTtr_C == 0.0) return V;
    const Branch& b = rising ? heating_ : cooling_;
    const double T = interpolate(b.delta, b.T, delta_mm);
    const double Ls = steadyLoss_W(T), La = steadyLoss_W(T + dTtr_C);
    // Below the first steady state off ambient (no stroke yet) there is no loss to scale by:
    // the heat-loss scale alone.
    const double ratio2 = Ls > 0 && La >= 0 ? hScale * La / Ls : hScale;
    return V * std::sqrt(std::max(0.0, ratio2));
}

double SteadyStateMap::displacementAt(double V, bool rising) const {
    const Branch& b = rising ? heating_ : cooling_;
    return interpolate(b.V, b.delta, V);
}

} // namespace sma::ctrl
