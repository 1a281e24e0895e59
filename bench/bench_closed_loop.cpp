// Cost of the closed displacement loop per sample (issue 23: estimator + controller, within the
// 10 ms period with >= 5x margin): ClosedLoop::step on a recorded-like stream (thesis-decaying,
// 60 s at 100 Hz, 0.05 ohm) with selfsense feedback, and the controller alone (feedback none:
// set-point, feed-forward and the heat-only PID). "per_step" is CPU seconds per sample.
// The loop's latency on the rig is one DAQ block (5 samples, 50 ms at 100 Hz: the voltage of a
// block's last sample is applied) plus this cost.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "control/closed_loop.h"
#include "control/setpoint_profile.h"
#include "control/steady_state_map.h"
#include "estimators/estimator.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

using namespace sma;

namespace {

const std::vector<ctrl::ControlInput>& stream() {
    static const std::vector<ctrl::ControlInput> rows = [] {
        std::vector<ctrl::ControlInput> out;
        const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
        SimulatedExperimentOptions opt;
        opt.seed = 3;
        runSimulatedExperiment(model, loadWaveform("thesis-decaying"), opt, [&](const ExperimentRow& r) {
            ctrl::ControlInput in;
            in.t_s = r.t_s;
            in.V_sma_V = r.V_sma_V;
            in.R_meas_ohm = r.R_meas_ohm;
            in.delta_meas_mm = r.delta_meas_mm;
            out.push_back(in);
        });
        return out;
    }();
    return rows;
}

void runLoop(benchmark::State& state, ctrl::Feedback fb) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const SmaModel model(p, SystemKind::Spring);
    auto map = std::make_shared<const ctrl::SteadyStateMap>(model);
    const Waveform ref = ctrl::loadSetpoint("setpoint-steps").resolve(map->stroke_mm());
    const auto& rows = stream();
    for (auto _ : state) {
        ctrl::ClosedLoop loop(ref, map, ctrl::ControlGains{}, fb,
                              fb == ctrl::Feedback::Estimate ? est::makeEstimator("selfsense", p, SystemKind::Spring)
                                                             : nullptr);
        double sum = 0;
        for (const auto& in : rows) sum += loop.step(in, in.t_s, 7.0).u_V;
        benchmark::DoNotOptimize(sum);
    }
    state.counters["per_step"] =
        benchmark::Counter(static_cast<double>(rows.size()), benchmark::Counter::kIsIterationInvariantRate |
                                                                 benchmark::Counter::kInvert);
}

void BM_ClosedLoopSelfsense(benchmark::State& state) { runLoop(state, ctrl::Feedback::Estimate); }
void BM_ClosedLoopControllerOnly(benchmark::State& state) { runLoop(state, ctrl::Feedback::None); }

} // namespace

BENCHMARK(BM_ClosedLoopSelfsense)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosedLoopControllerOnly)->Unit(benchmark::kMillisecond);
