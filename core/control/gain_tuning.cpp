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

double trackingCost(const TrackingFigures& f) { return std::isfinite(f.rms_mm) ? f.rms_mm * f.rms_mm : 1e3; }

const std::vector<TargetWire>& targetWires() {
    static const std::vector<TargetWire> w{{"matched", {}},
                                           {"h x0.9", {0.9, 1, 0, 0, 1}},
                                           {"h x1.3", {1.3, 1, 0, 0, 1}},
                                           {"Cv x0.9", {1, 0.9, 0, 0, 1}},
                                           {"+5 C", {1, 1, 5, 0, 1}},
                                           {"stiffness x1.05", {1, 1, 0, 0, 1.05}}};
    return w;
}

GainTuningOptions GainTuningOptions::targets() {
    GainTuningOptions o;
    o.targetsCost = true;
    o.tuneSeeds = {21};
    o.reportSeeds = {22, 23, 24, 25};
    return o;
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
    const Waveform sine = loadSetpoint("setpoint-sine-0.05Hz").resolve(map.stroke_mm());
    const std::vector<TargetWire> matched{{"matched", {}}};
    const std::vector<TargetWire>& wires = o.targetsCost ? targetWires() : matched;
    // One seed: the mean figures of the steps (and, for the targets cost, of the sine in *sineFig)
    // and the mean cost over the wires and profiles.
    auto run = [&](const ControlGains& g, std::uint64_t seed, double* cost, TrackingFigures* sineFig = nullptr) {
        ClosedLoopSimOptions s = o.sim;
        s.seed = seed;
        std::vector<TrackingFigures> fs, fsSine;
        double c = 0;
        for (const TargetWire& w : wires) {
            fs.push_back(trackingFigures(simulateClosedLoop(p, system, w.adjust, steps, g, o.feedback, s), true));
            c += stepResponseCost(fs.back());
            if (!o.targetsCost) continue;
            fsSine.push_back(trackingFigures(simulateClosedLoop(p, system, w.adjust, sine, g, o.feedback, s), false));
            c += trackingCost(fsSine.back());
        }
        if (cost) *cost = c / double(wires.size() * (o.targetsCost ? 2 : 1));
        if (sineFig && !fsSine.empty()) *sineFig = mean(fsSine);
        return fs.size() == 1 ? fs.front() : mean(fs);
    };
    int evaluations = 0;
    auto objective = [&](const std::vector<double>& x, double) {
        double c = 0;
        for (auto seed : o.tuneSeeds) {
            double ci = 0;
            run(withLogs(o.start, x), seed, &ci);
            c += ci / double(o.tuneSeeds.size());
        }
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
    std::vector<TrackingFigures> tuned, tunedSine;
    for (auto seed : o.tuneSeeds) {
        TrackingFigures f;
        tuned.push_back(run(out.gains, seed, nullptr, &f));
        tunedSine.push_back(f);
    }
    out.tuned = mean(tuned);
    out.targetsCost = o.targetsCost;
    out.reportSeeds = o.reportSeeds;
    if (o.targetsCost) out.tunedSine = mean(tunedSine);
    for (auto seed : o.reportSeeds) {
        TrackingFigures f;
        out.report.push_back(run(out.gains, seed, nullptr, &f));
        if (o.targetsCost) out.reportSine.push_back(f);
    }
    return out;
}

std::vector<TuningReportRow> reportRows(const GainTuningResult& r) {
    // The targets cost's figures are means over its wires, per profile.
    std::vector<TuningReportRow> rows;
    rows.push_back({r.targetsCost ? "tuning seed, steps" : "tuning seeds (mean)", r.tuned, true});
    if (r.targetsCost) rows.push_back({"tuning seed, sine", r.tunedSine, false});
    for (std::size_t i = 0; i < r.report.size() && i < r.reportSeeds.size(); ++i) {
        const std::string seed = "report seed " + std::to_string(r.reportSeeds[i]);
        rows.push_back({r.targetsCost ? seed + ", steps" : seed, r.report[i], true});
        if (i < r.reportSine.size()) rows.push_back({seed + ", sine", r.reportSine[i], false});
    }
    return rows;
}

} // namespace sma::ctrl
