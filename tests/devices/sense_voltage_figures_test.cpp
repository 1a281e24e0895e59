// What the ADC averaging and the sensing voltage buy the estimate, scored against the simulated
// plant's truth. (Against the simulated laser it cannot be told: the laser channel's 0.12 mm
// counts, with 0.5 mV of noise, are not dithered, and its own error of ~0.03 mm, which averaging
// shrinks to ~0.025, swamps the estimate's.) The rig's processor plays the waveform on the
// lock-step simulated DAQ, as in `smasense-cli run --as-fast-as-possible`; the truth is read at
// the end of each 5-sample block; `selfsense` runs over the conditioned samples as
// `smasense-cli estimate` does (R_var_ohm2 included).
//
// The table of docs/devices.md ("Sensing voltage"):
//   SMA_FIGURES=1 build/tests/devices/smadevices_tests --gtest_filter='RigSenseVoltageFigures.*'
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <QCoreApplication>

#include "devices/psu/analog_programmed_supply.h"
#include "devices/factory/rig_factory.h"
#include "devices/rig/rig_processor.h"
#include "devices/simulated/simulated_daq.h"
#include "estimators/offline_run.h"
#include "model/material_params.h"
#include "waveform/waveform_loader.h"

using namespace sma::dev;

namespace {

struct Score {
    double rmseTrue_mm = NAN;
    double rmseLaser_mm = NAN; // what `smasense-cli estimate` reports (rmse_mm)
    double coolingRShare = NAN; // share of the samples in the program's 0 V half with a finite R
};

Score runCase(const std::string& wave, bool averaging, double sense_V, double hScale, std::uint64_t seed) {
    RigConfig cfg = defaultSimulatedRig();
    cfg.simulation.realTime = false;
    cfg.simulation.adcAveraging = averaging;
    cfg.simulation.seed = seed;
    cfg.simulation.deviation.hScale = hScale;
    cfg.senseVoltage_V = sense_V;
    SimulatedDaq daq(cfg);
    AnalogProgrammedSupply psu(&daq, cfg.analog);
    RigProcessor proc(cfg, &daq, &psu, true);
    QObject ctx;
    std::vector<RigSample> samples;
    std::vector<double> truthAt; // per sample: the plant's delta at block ends, else NaN
    std::uint64_t last = 0;
    QObject::connect(&proc, &RigProcessor::processed, &ctx, [&](const RigBlockPtr& b) {
        samples.insert(samples.end(), b->samples.begin(), b->samples.end());
        truthAt.resize(samples.size(), NAN);
        truthAt.back() = daq.truth().delta_mm; // the processor runs in the DAQ's emission
        last = b->samples.back().seq;
    });
    daq.open();
    psu.open();
    psu.setOutputEnabled(true);
    proc.begin();
    daq.startStreaming(cfg.rateHz);
    proc.arm();
    const sma::Waveform w = sma::loadWaveform(wave);
    proc.play(w);
    while (samples.empty() || !(samples.back().program_t_s >= w.duration_s())) {
        QCoreApplication::processEvents(); // the analog supply posts its DAQ output
        daq.acknowledge(last);
        proc.acknowledged(last);
    }
    sma::est::EstimationInput in;
    std::vector<double> rvar, laser;
    int cooling = 0, coolingR = 0;
    for (const RigSample& s : samples) {
        in.t.push_back(s.t_s);
        in.V.push_back(s.V_sma_V);
        in.R.push_back(s.R_meas_ohm);
        rvar.push_back(s.R_var_ohm2);
        laser.push_back(s.delta_meas_mm);
        if (s.V_cmd_V < 3.0 && std::isfinite(s.program_t_s)) { // the program's 0 V half
            ++cooling;
            coolingR += std::isfinite(s.R_meas_ohm);
        }
    }
    in.Rvar = &rvar;
    in.deltaTrue = &truthAt;
    in.deltaMeas = &laser;
    auto e = sma::est::makeEstimator("selfsense", sma::loadParams(cfg.simulation.params), sma::SystemKind::Spring);
    Score sc;
    const sma::est::RunMetrics m = sma::est::runEstimator(*e, in);
    sc.rmseTrue_mm = m.rmse_true_mm;
    sc.rmseLaser_mm = m.rmse_mm;
    sc.coolingRShare = cooling ? double(coolingR) / cooling : NAN;
    return sc;
}

} // namespace

TEST(RigSenseVoltageFigures, TheSensingVoltageKeepsRMeasurableThroughTheCoolingHalf) {
    const Score off = runCase("square-10s", true, 0.0, 1.0, 1), on = runCase("square-10s", true, 1.0, 1.0, 1);
    EXPECT_LT(off.coolingRShare, 0.1) << "0 V: no current, no R";
    EXPECT_GT(on.coolingRShare, 0.95);
    EXPECT_TRUE(std::isfinite(off.rmseTrue_mm) && std::isfinite(on.rmseTrue_mm));
    EXPECT_LT(on.rmseTrue_mm, 0.1);
}

TEST(RigSenseVoltageFigures, Table) {
    if (!std::getenv("SMA_FIGURES")) GTEST_SKIP() << "set SMA_FIGURES=1 to print the table of docs/devices.md";
    const struct {
        const char* label;
        bool averaging;
        double sense_V;
    } cases[] = {{"1 conversion (firmware 1.0), no sensing", false, 0.0},
                 {"averaged, no sensing", true, 0.0},
                 {"averaged, sensing 1.0 V", true, 1.0},
                 {"averaged, sensing 1.5 V", true, 1.5},
                 {"averaged, sensing 2.0 V", true, 2.0}};
    const int seeds = 6;
    for (const char* wave : {"square-10s", "square-5s", "square-2s"}) {
        for (double h : {1.0, 0.9}) {
            std::printf("[ info ] %s, wire h x%.1f, selfsense, seeds 1-%d: displacement RMSE vs the truth (mm)\n", wave,
                        h, seeds);
            for (const auto& c : cases) {
                double sum = 0, sumLaser = 0;
                std::string per;
                for (int s = 1; s <= seeds; ++s) {
                    const Score r = runCase(wave, c.averaging, c.sense_V, h, std::uint64_t(s));
                    sum += r.rmseTrue_mm;
                    sumLaser += r.rmseLaser_mm;
                    char buf[16];
                    std::snprintf(buf, sizeof buf, " %.4f", r.rmseTrue_mm);
                    per += buf;
                }
                std::printf("[ info ]   %-40s mean %.4f  per seed%s  (vs the laser: mean %.4f)\n", c.label, sum / seeds,
                            per.c_str(), sumLaser / seeds);
            }
        }
    }
}
