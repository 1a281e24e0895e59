// The rig's resistance noise as identifiability --chain rig weighs the samples: the simulated
// rig's own chain, blind at 0 V, less noisy with the firmware's averaging.
#include <gtest/gtest.h>

#include <cmath>

#include "devices/firmware/sma_daq/fw_oversample.h"
#include "devices/rig/rig_resistance_noise.h"
#include "devices/rig/signal_conditioner.h"

using namespace sma::dev;

TEST(RigResistanceNoise, IsTheConditionersVarianceAtTheWiresReadings) {
    const RigConfig rig = defaultSimulatedRig();
    const double R = 20.0, V = 3.0, VT = V * (R + rig.conditioning.R0_ohm) / R;
    const SignalConditioner sc(rig.conditioning);
    const int n = smaAdcAverages(100);
    EXPECT_EQ(n, 16);
    EXPECT_DOUBLE_EQ(rigResistanceSd(rig, V, R), std::sqrt(sc.resistanceVariance(VT, V, n)));
}

TEST(RigResistanceNoise, NoResistanceAtZeroVoltsOrWhereTheRigWouldDropIt) {
    const RigConfig rig = defaultSimulatedRig();
    EXPECT_TRUE(std::isnan(rigResistanceSd(rig, 0.0, 20.0)));
    EXPECT_TRUE(std::isnan(rigResistanceSd(rig, 0.01, 20.0)));  // below one ADC step of current
    EXPECT_TRUE(std::isnan(rigResistanceSd(rig, 3.0, 0.0)));
    EXPECT_TRUE(std::isfinite(rigResistanceSd(rig, 1.0, 20.0)));
}

TEST(RigResistanceNoise, TheFirmwaresAveragingLowersItAndLowDriveRaisesIt) {
    RigConfig averaged = defaultSimulatedRig(), single = averaged;
    single.simulation.adcAveraging = false;
    EXPECT_LT(rigResistanceSd(averaged, 3.0, 20.0), 0.5 * rigResistanceSd(single, 3.0, 20.0));
    EXPECT_GT(rigResistanceSd(averaged, 0.5, 20.0), 3.0 * rigResistanceSd(averaged, 5.0, 20.0));
}

TEST(RigResistanceNoise, ARigWithoutAStatedChannelNoiseIsRefusedNamingTheField) {
    RigConfig rig = defaultSimulatedRig();
    rig.source = "my-rig.json";
    rig.conditioning.channelNoise_V = std::nan("");
    try {
        rigResistanceSd(rig, 3.0, 20.0);
        FAIL() << "accepted";
    } catch (const RigConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("my-rig.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("channel_noise_V"), std::string::npos) << e.what();
    }
}
