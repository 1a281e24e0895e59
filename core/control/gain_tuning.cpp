#include "control/gain_tuning.h"

#include <cmath>

#include "calibration/nelder_mead.h"
#include "control/setpoint_profile.h"
#include "control/steady_state_map.h"

namespace sma::ctrl {

double stepResponseCost(const TrackingFigures& f) {
    if (!std::isfinite(f.rms_mm)) return 1e3;
    const double settle = std::isfinite(f.settle_s) ? f.settle_s : 40.0;  // never settled: a whole step and more
    return f.rms_mm * f.rms_mm + 10.0 * f.overshoot_mm * f.overshoot_mm + 1e-3 * settle;
}

namespace {
ControlGains withLogs(ControlGains g, const std::vector<double>& x) {
    g.Kp_V_per_mm = std::exp(x[0]);
    g.Ki_V_per_mm_s = std::exp(x[1]);
    g.Kd_V_s_per_mm = std::exp(x[2]);
    return g;
}

TrackingFigures mean(const std::vector<TrackingFigures>& v) {
    TrackingFigures m;
    for (const auto& f : v) {
        m.rms_mm += f.rms_mm / double(v.size());
        m.overshoot_mm += f.overshoot_mm / double(v.size());
        m.settle_s += f.settle_s / double(v.size());
        m.maxU_V = std::max(m.maxU_V, f.maxU_V);
    }
    return m;
}
} // namespace

GainTuningResult tuneGains(const MaterialParams& p, SystemKind system, const GainTuningOptions& o,
                           const std::function<void(int, double)>& progress) {
    SteadyStateOptions so;
    so.maxVoltage_V = o.sim.maxVoltage_V;
    so.maxTemperature_C = o.sim.maxTemperature_C;
    const SteadyStateMap map(SmaModel(p, system), so);
    const Waveform steps = loadSetpoint("setpoint-steps").resolve(map.stroke_mm());
    auto run = [&](const ControlGains& g, std::uint64_t seed) {
        ClosedLoopSimOptions s = o.sim;
        s.seed = seed;
        return trackingFigures(simulateClosedLoop(p, system, {}, steps, g, o.feedback, s), true);
    };
    int evaluations = 0;
    auto objective = [&](const std::vector<double>& x, double) {
        std::vector<TrackingFigures> fs;
        for (auto seed : o.tuneSeeds) fs.push_back(run(withLogs(o.start, x), seed));
        double c = 0;
        for (const auto& f : fs) c += stepResponseCost(f) / double(fs.size());
        if (progress) progress(++evaluations, c);
        return c;
    };
    cal::NelderMeadOptions nm;
    nm.maxEvaluations = o.maxEvaluations;
    nm.maxIterations = o.maxEvaluations;
    nm.initialStep = 0.7;  // a factor of two per coordinate
    nm.xTol = 0.02;
    nm.fTol = 1e-3;
    nm.restarts = 0;
    const std::vector<double> x0{std::log(std::max(1e-3, o.start.Kp_V_per_mm)),
                                 std::log(std::max(1e-3, o.start.Ki_V_per_mm_s)),
                                 std::log(std::max(1e-3, o.start.Kd_V_s_per_mm))};
    const cal::NelderMeadResult r = cal::nelderMead(cal::parallelBatch({objective}), x0, nm);
    GainTuningResult out;
    out.gains = withLogs(o.start, r.x);
    out.cost = r.f;
    out.evaluations = r.evaluations;
    std::vector<TrackingFigures> tuned;
    for (auto seed : o.tuneSeeds) tuned.push_back(run(out.gains, seed));
    out.tuned = mean(tuned);
    for (auto seed : o.reportSeeds) out.report.push_back(run(out.gains, seed));
    return out;
}

} // namespace sma::ctrl
