// Cost of the estimators of issue 25: the smoother and the particle filter per sample on the
// benchmark stream of bench_estimators.cpp (thesis-decaying, 60 s at 100 Hz, 0.05 ohm), an
// ANN-I on ekf-explicit per sample, and one hour at 100 Hz through the smoother (target: 10 s).
// One iteration runs the whole stream through runEstimator (the smoother's passes are in
// prepare()); "per_step" is CPU seconds per sample (SI prefix).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "calibration/ann_training.h"
#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "estimators/particle_filter.h"
#include "model/material_params.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

#include <unistd.h>

using namespace sma;

namespace {

struct Stream {
    est::EstimationInput in;
    std::vector<double> laser, truth;
};

Stream simulate(const Waveform& w, std::uint64_t seed, double hScale = 1.0) {
    Stream out;
    MaterialParams plant = loadParams("thesis-table-3.1");
    plant.convection.scale = hScale;
    const SmaModel model(plant, SystemKind::Spring);
    SimulatedExperimentOptions opt;
    opt.seed = seed;
    runSimulatedExperiment(model, w, opt, [&](const ExperimentRow& r) {
        out.in.t.push_back(r.t_s);
        out.in.V.push_back(r.V_sma_V);
        out.in.R.push_back(r.R_meas_ohm);
        out.laser.push_back(r.delta_meas_mm);
        out.truth.push_back(r.delta_true_mm);
    });
    return out;
}

const Stream& decaying() {
    static const Stream s = simulate(loadWaveform("thesis-decaying"), 7);
    return s;
}

void perStep(benchmark::State& st, double steps) {
    st.counters["per_step"] =
        benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(steps));
}

void BM_OfflineEstimator(benchmark::State& st, const std::string& name) {
    const Stream& s = decaying();
    auto e = est::makeEstimator(name, loadParams("thesis-table-3.1"), SystemKind::Spring);
    e->setWorkerThreads(1);  // the cost per sample of one core (the smoother can use two)
    double sink = 0;
    for (auto _ : st) {
        sink += est::runEstimator(*e, s.in).rmse_mm;
        benchmark::DoNotOptimize(sink);
    }
    perStep(st, double(s.in.t.size()));
}
BENCHMARK_CAPTURE(BM_OfflineEstimator, selfsense, std::string("selfsense"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OfflineEstimator, smoother, std::string("smoother"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OfflineEstimator, pf, std::string("pf"))->Unit(benchmark::kMillisecond)->Iterations(2);

// ANN-I on ekf-explicit: a net trained (outside the timing) on the stream itself.
void BM_AnnOnEkfExplicit(benchmark::State& st) {
    const Stream& s = decaying();
    cal::AnnTrainingInput ti;
    ti.source = "bench";
    ti.input = s.in;
    ti.laser = s.laser;
    cal::AnnTrainingOptions o;
    o.params = loadParams("thesis-table-3.1");
    o.maxEpochs = 50;
    const cal::AnnTrainingResult r = cal::trainAnn({ti}, o);
    const std::string path =
        (std::filesystem::temp_directory_path() / ("smasense-bench-ann-" + std::to_string(::getpid()) + ".json")).string();
    r.net.save(path);
    auto e = est::makeEstimator("ann:" + path, o.params, SystemKind::Spring);
    std::filesystem::remove(path);
    double sink = 0;
    for (auto _ : st) {
        sink += est::runEstimator(*e, s.in).rmse_mm;
        benchmark::DoNotOptimize(sink);
    }
    perStep(st, double(s.in.t.size()));
    st.counters["train_s"] = r.seconds;
}
BENCHMARK(BM_AnnOnEkfExplicit)->Unit(benchmark::kMillisecond);

// One hour at 100 Hz (360 001 samples) through the smoother, in memory, on 1 and 2 threads (the
// first argument): "seconds" is the wall time of the whole runEstimator (the forward pass, the
// blocks' re-runs and the backward pass), the benchmark's CPU column the process's CPU time (both
// threads). The second argument is the record: 0, a 20 s 0-7-0 V triangle repeated on the matched
// wire (N carries the weight: one hypothesis re-run); 1, square-10s repeated (5 s at 6.2 V, 5 s at
// 0 V) on a wire with h x 0.9 and no R while the drive is at 0 V, as the rig measures: the learned
// terms of A carry the weight, so the re-run is theirs (entry 65).
void BM_SmootherOneHour(benchmark::State& st) {
    static const Stream triangle = [] {
        std::vector<Waveform::Point> pts;
        for (int k = 0; k <= 180; ++k) {
            pts.emplace_back(20.0 * k, 0.0);
            if (k < 180) pts.emplace_back(20.0 * k + 10.0, 7.0);
        }
        return simulate(Waveform::pwl(pts, 3600.0, 10.0), 11);
    }();
    static const Stream square = [] {
        std::vector<Waveform::Point> pts;
        for (int k = 0; k < 360; ++k) {
            pts.emplace_back(10.0 * k, 6.2);
            pts.emplace_back(10.0 * k + 4.999, 6.2);
            pts.emplace_back(10.0 * k + 5.0, 0.0);
            pts.emplace_back(10.0 * k + 9.999, 0.0);
        }
        Stream s = simulate(Waveform::pwl(pts, 3600.0, 10.0), 11, 0.9);
        for (std::size_t k = 0; k < s.in.R.size(); ++k)
            if (s.in.V[k] < 0.1) s.in.R[k] = std::nan("");
        return s;
    }();
    const Stream& s = st.range(1) == 1 ? square : triangle;
    auto e = est::makeEstimator("smoother", loadParams("thesis-table-3.1"), SystemKind::Spring);
    e->setWorkerThreads(static_cast<std::size_t>(st.range(0)));
    double seconds = 0, sink = 0;
    for (auto _ : st) {
        const est::RunMetrics m = est::runEstimator(*e, s.in);
        seconds += m.us_per_step * 1e-6 * double(m.steps);
        sink += m.rmse_mm;
        benchmark::DoNotOptimize(sink);
    }
    st.counters["rows"] = double(s.in.t.size());
    st.counters["seconds"] = benchmark::Counter(seconds, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_SmootherOneHour)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// The particle filter against the exact Bayes estimate (smasense-cli bayes-oracle --waveform
// thesis-full --seed S [--plant h0.9]): RMSE against the truth on thesis-full. Arguments: the
// particle count; the matched wire (0) or h x 0.9 (1); the record's noise seed (entry 62 tuned
// the move on 1-4, 5-8 held out); what the filter is given of what the oracle knows: 0 nothing
// (as "pf"; its like-for-like yardstick is bayes-oracle --unknowns 5, which learns them too), 1 R_s
// and the stiffness (their prior spreads ~0: like for like with the default oracle), 2 the
// stiffness alone; the move's Metropolis-Hastings steps, the re-run budget 6 per step (1 as "pf";
// 0 the filter before entry 62, resampling only copies; 2 with 2048 particles the "four times as
// hard" filter of entry 62). Each case runs the filter with seeds 1 and 2: one record's figure
// depends on the filter's own draws (without the move by 0.007-0.013 mm on matched seed 1), so
// "rmse_true_mm" is the root mean square of the two, "rmse_seed1_mm" and "rmse_seed2_mm" each;
// "moves" and "acceptance" the move's (seed 1), "per_step" the CPU cost per sample (both runs).
void BM_ParticleFilterAccuracy(benchmark::State& st) {
    const double hScale = st.range(1) == 0 ? 1.0 : 0.9;
    Stream s = simulate(loadWaveform("thesis-full"), static_cast<std::uint64_t>(st.range(2)), hScale);
    s.in.deltaTrue = &s.truth;
    MaterialParams set = loadParams("thesis-table-3.1");
    if (st.range(3) == 1) set.uncertainty.R_series_sd_ohm = 1e-9;
    if (st.range(3) >= 1) set.uncertainty.stiffness_rel_sd = 1e-9;
    const SmaModel model(set, SystemKind::Spring);
    double rmse[2] = {0, 0}, moves = 0, acceptance = 0;
    for (auto _ : st) {
        for (int k = 0; k < 2; ++k) {
            est::ParticleFilterOptions o;
            o.particles = static_cast<int>(st.range(0));
            o.moveSteps = static_cast<int>(st.range(4));
            o.moveBudget = 6.0 * double(o.moveSteps);
            o.seed = static_cast<std::uint64_t>(k + 1);
            est::ParticleFilter pf(model, est::EstimatorSettings{}, o);
            rmse[k] = est::runEstimator(pf, s.in).rmse_true_mm;
            if (k == 0) {
                moves = double(pf.moves());
                acceptance = pf.acceptance();
            }
        }
        benchmark::DoNotOptimize(rmse);
    }
    st.counters["rmse_true_mm"] = std::sqrt(0.5 * (rmse[0] * rmse[0] + rmse[1] * rmse[1]));
    st.counters["rmse_seed1_mm"] = rmse[0];
    st.counters["rmse_seed2_mm"] = rmse[1];
    st.counters["moves"] = moves;
    st.counters["acceptance"] = acceptance;
    perStep(st, 2.0 * double(s.in.t.size()));
}
BENCHMARK(BM_ParticleFilterAccuracy)
    ->ArgsProduct({{1024, 2048, 4096}, {0, 1}, {1, 2, 3, 4, 5, 6, 7, 8}, {0, 1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

} // namespace
