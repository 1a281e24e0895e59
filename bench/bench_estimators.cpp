// Per-step cost of every estimator on a realistic sample stream, and a one-hour 100 Hz
// recording through ukf end to end (CSV read included).
//
// Stream: the thesis-decaying waveform (60 s at 100 Hz, major then minor loops) simulated
// with the Table 3.1 set and 0.05 Ω resistance noise, precomputed once. One benchmark
// iteration runs the whole stream (reset + 6001 steps); the "per_step" counter (CPU seconds
// per step, SI prefix: "596n" = 596 ns) is the figure to read. Targets (issue 3 §5):
// ekf-explicit, ukf <= 1 µs; ekf-aug <= 2 µs; ekf-varq <= 5 µs; ekf-implicit <= 10 µs.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "io/recording_reader.h"
#include "io/recording_writer.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

#include <unistd.h>

using namespace sma;

namespace {

struct Stream {
    std::vector<est::Sample> samples;
};

const Stream& decayingStream() {
    static const Stream s = [] {
        Stream out;
        const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
        SimulatedExperimentOptions opt;
        opt.seed = 7;
        runSimulatedExperiment(model, loadWaveform("thesis-decaying"), opt, [&](const ExperimentRow& r) {
            out.samples.push_back(est::Sample{r.t_s, r.V_sma_V, r.R_meas_ohm});
        });
        return out;
    }();
    return s;
}

void BM_EstimatorStep(benchmark::State& st, const std::string& name, bool regenerate) {
    const Stream& s = decayingStream();
    est::EstimatorSettings settings;
    settings.regenerateSigmaPoints = regenerate;
    auto e = est::makeEstimator(name, loadParams("thesis-table-3.1"), SystemKind::Spring, settings);
    double sink = 0;
    for (auto _ : st) {
        e->reset();
        for (const est::Sample& smp : s.samples) sink += e->step(smp).delta_mm;
        benchmark::DoNotOptimize(sink);
    }
    const double steps = static_cast<double>(s.samples.size());
    // Seconds per step (printed with an SI prefix: "850n" = 850 ns).
    st.counters["per_step"] =
        benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(steps));
}

BENCHMARK_CAPTURE(BM_EstimatorStep, ekf_explicit, std::string("ekf-explicit"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstimatorStep, ukf, std::string("ukf"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstimatorStep, ukf_regenerate, std::string("ukf"), true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstimatorStep, ekf_aug, std::string("ekf-aug"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstimatorStep, ekf_varq, std::string("ekf-varq"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstimatorStep, ekf_implicit, std::string("ekf-implicit"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstimatorStep, openloop, std::string("openloop"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EstimatorStep, selfsense, std::string("selfsense"), false)->Unit(benchmark::kMillisecond);

// selfsense on each bias system with its own parameter set (the CLI's defaults: thesis-table-3.1
// on the spring, thesis-table-6.1 on the beam), over the thesis-full waveform simulated with the
// matched plant (seed 7, 0.05 Ω), so the two systems are compared on the same drive.
const Stream& fullStream(SystemKind system) {
    static const auto make = [](SystemKind k) {
        Stream out;
        const SmaModel model(loadParams(k == SystemKind::Beam ? "thesis-table-6.1" : "thesis-table-3.1"), k);
        SimulatedExperimentOptions opt;
        opt.seed = 7;
        runSimulatedExperiment(model, loadWaveform("thesis-full"), opt, [&](const ExperimentRow& r) {
            out.samples.push_back(est::Sample{r.t_s, r.V_sma_V, r.R_meas_ohm});
        });
        return out;
    };
    static const Stream spring = make(SystemKind::Spring), beam = make(SystemKind::Beam);
    return system == SystemKind::Beam ? beam : spring;
}

void BM_SelfsenseFull(benchmark::State& st, SystemKind system) {
    const Stream& s = fullStream(system);
    auto e = est::makeEstimator("selfsense", loadParams(system == SystemKind::Beam ? "thesis-table-6.1" : "thesis-table-3.1"),
                                system, est::EstimatorSettings{});
    double sink = 0;
    for (auto _ : st) {
        e->reset();
        for (const est::Sample& smp : s.samples) sink += e->step(smp).delta_mm;
        benchmark::DoNotOptimize(sink);
    }
    const double steps = static_cast<double>(s.samples.size());
    st.counters["per_step"] =
        benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(steps));
}
BENCHMARK_CAPTURE(BM_SelfsenseFull, spring, SystemKind::Spring)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SelfsenseFull, beam, SystemKind::Beam)->Unit(benchmark::kMillisecond);

// One hour at 100 Hz (360 001 rows): a 20 s 0-7-0 V triangle repeated, simulated and
// written with RecordingWriter to a temporary file (outside the timing; removed at the end).
// Each iteration reads it (readRecording), extracts the channels and runs ukf over every
// sample. Target: under one second.
void writeOneHourRecording(const std::string& path) {
    std::vector<Waveform::Point> pts;
    for (int k = 0; k <= 180; ++k) {
        pts.emplace_back(20.0 * k, 0.0);
        if (k < 180) pts.emplace_back(20.0 * k + 10.0, 7.0);
    }
    const Waveform w = Waveform::pwl(pts, 3600.0, 10.0);
    const SmaModel model(loadParams("thesis-table-3.1"), SystemKind::Spring);
    RecordingMetadata meta{{"params", "thesis-table-3.1"}, {"system", "spring"}, {"waveform", "triangle-20s-1h"}};
    RecordingWriter writer(path, meta, experimentColumns());
    double row[13];
    SimulatedExperimentOptions opt;
    opt.seed = 11;
    runSimulatedExperiment(model, w, opt, [&](const ExperimentRow& r) {
        rowValues(r, row);
        writer.appendRow(row, 13);
    });
    writer.close();
}

void BM_UkfOneHourEndToEnd(benchmark::State& st) {
    const std::string path =
        (std::filesystem::temp_directory_path() / ("smasense-bench-1h-" + std::to_string(::getpid()) + ".csv")).string();
    writeOneHourRecording(path);
    const MaterialParams params = loadParams("thesis-table-3.1");
    double sink = 0, filterSeconds = 0;
    long long steps = 0;
    for (auto _ : st) {
        const Recording rec = readRecording(path);
        const est::EstimationInput in = est::estimationInput(rec);
        auto e = est::makeEstimator("ukf", params, SystemKind::Spring);
        const est::RunMetrics m = est::runEstimator(*e, in);
        sink += m.rmse_true_mm;
        steps = m.steps;
        filterSeconds += m.us_per_step * 1e-6 * static_cast<double>(m.steps);
        benchmark::DoNotOptimize(sink);
    }
    std::error_code ec;
    std::filesystem::remove(path, ec);
    st.counters["rows"] = static_cast<double>(steps);
    // Wall seconds inside step() per iteration (the rest is reading and parsing the CSV).
    st.counters["filter_s"] = benchmark::Counter(filterSeconds, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_UkfOneHourEndToEnd)->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace
