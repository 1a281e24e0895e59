// The resistance noise of the simulated rig at a constant drive, with the firmware's averaging
// (16 conversions per channel at 100 Hz, fw_oversample.h) and without (one conversion, firmware
// 1.0), against what the conditioner propagates for it (R_var_ohm2, (4.2) with
// adcReadingVariance_counts2). It prints the table of docs/devices.md ("R noise"):
//   build/tests/devices/smadevices_tests --gtest_filter='SimulatedRigNoise.*'
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "devices/factory/rig_factory.h"
#include "devices/rig/signal_conditioner.h"
#include "devices/simulated/simulated_daq.h"

using namespace sma::dev;

namespace {

struct Noise {
    double R_mean = 0, sd = 0, predictedSd = 0, rmsVsTruth = 0, nanShare = 0;
};

// V_T across wire + R0 held for 5 s (the wire settles: C/G = 0.7 s), then 20 s measured at 100 Hz.
Noise measure(double V_T, bool averaging) {
    RigConfig cfg = defaultSimulatedRig();
    cfg.simulation.realTime = false;
    cfg.simulation.adcAveraging = averaging;
    SimulatedDaq daq(cfg);
    SignalConditioner cond(cfg.conditioning);
    QObject ctx;
    std::vector<RigSample> got;
    std::vector<std::pair<double, double>> atTruth; // (R_meas, R_true) at each block's last sample
    std::uint64_t last = 0;
    QObject::connect(&daq, &DaqDevice::samplesReady, &ctx, [&](const RawBlockPtr& b) {
        for (const RawSample& r : b->samples) got.push_back(cond.condition(r));
        last = b->samples.back().seq;
        atTruth.emplace_back(got.back().R_meas_ohm, daq.truth().R_ohm);
    });
    daq.open();
    daq.startStreaming(100);
    daq.setOutput(V_T / (cfg.analog.gain * cfg.analog.fullScale_V));
    while (got.size() < 2500) daq.acknowledge(last);
    Noise n;
    double sum = 0, sum2 = 0, var = 0, err2 = 0;
    int k = 0, nan = 0, kt = 0;
    for (std::size_t i = 500; i < got.size(); ++i) {
        if (!std::isfinite(got[i].R_meas_ohm)) {
            ++nan;
            continue;
        }
        sum += got[i].R_meas_ohm;
        sum2 += got[i].R_meas_ohm * got[i].R_meas_ohm;
        var += got[i].R_var_ohm2;
        ++k;
    }
    for (std::size_t j = 100; j < atTruth.size(); ++j)
        if (std::isfinite(atTruth[j].first)) {
            err2 += std::pow(atTruth[j].first - atTruth[j].second, 2);
            ++kt;
        }
    n.R_mean = sum / k;
    n.sd = std::sqrt(sum2 / k - n.R_mean * n.R_mean);
    n.predictedSd = std::sqrt(var / k);
    n.rmsVsTruth = std::sqrt(err2 / kt);
    n.nanShare = double(nan) / double(got.size() - 500);
    return n;
}

} // namespace

TEST(SimulatedRigNoise, AveragingCutsTheResistanceNoiseAsTheConditionerPredicts) {
    std::printf("[ info ] R noise, simulated rig (0.01 V per reading, 10-bit, 100 Hz), 20 s at each V_T:\n"
                "[ info ]  V_T |  R mean | sd 1 conv. (pred.) | rms vs truth | sd 16 conv. (pred.) | rms vs truth | ratio\n");
    for (double V : {1.0, 2.0, 3.0, 5.0, 7.0, 9.0}) {
        const Noise one = measure(V, false), avg = measure(V, true);
        std::printf("[ info ] %4.0f | %7.3f | %6.3f (%6.3f) ohm  | %6.3f ohm   | %6.4f (%6.4f) ohm  | %6.4f ohm   | %4.1f\n",
                    V, avg.R_mean, one.sd, one.predictedSd, one.rmsVsTruth, avg.sd, avg.predictedSd, avg.rmsVsTruth,
                    one.sd / avg.sd);
        SCOPED_TRACE(V);
        // The propagation (4.2) describes both (first order: within 15 %).
        EXPECT_NEAR(one.predictedSd, one.sd, 0.06 * one.sd);  // worst measured 2.6 %
        EXPECT_NEAR(avg.predictedSd, avg.sd, 0.15 * avg.sd);
        // sqrt(16) = 4 for dithered readings (about one count of noise at the ADC).
        EXPECT_GT(one.sd / avg.sd, 3.3);
        EXPECT_LT(one.sd / avg.sd, 4.8);
        EXPECT_LT(avg.rmsVsTruth, 1.3 * avg.sd) << "no bias the averaging would hide";
        EXPECT_EQ(avg.nanShare, 0.0);
    }
}
