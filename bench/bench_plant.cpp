// Cost of the plant model: one right-hand side, one 1 ms RK4 sub-step, one 10 ms output
// step (100 Hz sampling) and a whole 60 s simulation at 100 Hz.
#include <benchmark/benchmark.h>

#include <cmath>

#include "model/material_params.h"
#include "sim/plant_simulator.h"
#include "sim/simulated_experiment.h"
#include "waveform/waveform_loader.h"

using namespace sma;

static void BM_ModelRates(benchmark::State& st) {
    SmaModel m(loadParams("thesis-table-3.1"), SystemKind::Spring);
    PhaseMemory mem{80, 66.7, 1.0, 0.71, 9.6e-4};
    double T = 72.0;
    for (auto _ : st) {
        ModelRates r = m.rates(T, 95.0, Transformation::Reverse, mem, 6.0);
        benchmark::DoNotOptimize(r);
        T += 1e-12;
    }
}
BENCHMARK(BM_ModelRates);

static void BM_PlantSubstep1ms(benchmark::State& st) {
    PlantSimulator sim(SmaModel(loadParams("thesis-table-3.1"), SystemKind::Spring), 1e-3);
    double t = 0;
    for (auto _ : st) {
        // A 0..7 V triangle of 20 s keeps the plant cycling through every zone.
        double ph = std::fmod(t, 20.0);
        double v = ph < 10 ? 0.7 * ph : 0.7 * (20 - ph);
        sim.advance(1e-3, v);
        t += 1e-3;
        benchmark::DoNotOptimize(sim.state());
    }
}
BENCHMARK(BM_PlantSubstep1ms);

static void BM_PlantStep10ms(benchmark::State& st) {
    PlantSimulator sim(SmaModel(loadParams("thesis-table-3.1"), SystemKind::Spring), 1e-3);
    double t = 0;
    for (auto _ : st) {
        double ph = std::fmod(t, 20.0);
        double v = ph < 10 ? 0.7 * ph : 0.7 * (20 - ph);
        sim.advance(1e-2, v);
        t += 1e-2;
        benchmark::DoNotOptimize(sim.state());
    }
}
BENCHMARK(BM_PlantStep10ms);

static void BM_Simulate60s(benchmark::State& st) {
    SmaModel m(loadParams("thesis-table-3.1"), SystemKind::Spring);
    Waveform w = loadWaveform("sine-0.1Hz");
    for (auto _ : st) {
        auto s = runSimulatedExperiment(m, w, {}, nullptr);
        benchmark::DoNotOptimize(s);
    }
}
BENCHMARK(BM_Simulate60s)->Unit(benchmark::kMillisecond);
