// The thesis signal chain: counts → volts through the ÷2 dividers (7.4),
// R_SMA by (4.2), displacement by (4.1) with V0 taken at the start.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "devices/firmware/sma_daq/fw_oversample.h"
#include "devices/rig/signal_conditioner.h"

using namespace sma::dev;

namespace {
RawSample raw(double a0, double a1, double a2) {
    RawSample r;
    r.counts = {a0, a1, a2};
    return r;
}
} // namespace

TEST(SignalConditioner, CountsBecomeVoltsThroughTheDividers) {
    SignalConditioner c{ConditioningConfig{}};
    // 512 of 1024 counts of 5 V is 2.5 V at the pin, ×2 divider = 5 V.
    EXPECT_DOUBLE_EQ(c.volts(512, 2.0), 5.0);
    EXPECT_DOUBLE_EQ(c.counts(5.0, 2.0), 512.0);
    const RigSample s = c.condition(raw(512, 409.6, 600));
    EXPECT_DOUBLE_EQ(s.V_T_V, 5.0);
    EXPECT_NEAR(s.V_sma_V, 4.0, 1e-12);
}

TEST(SignalConditioner, ResistanceFollowsTheDividerEquation) {
    SignalConditioner c{ConditioningConfig{}};
    EXPECT_NEAR(c.resistance(5.0, 4.0), 20.0, 1e-12); // 4 / (5 − 4) · 5 Ω
    EXPECT_NEAR(c.resistance(7.0, 5.6), 20.0, 1e-12);
    ConditioningConfig other;
    other.R0_ohm = 10.0;
    EXPECT_NEAR(SignalConditioner(other).resistance(3.0, 2.0), 20.0, 1e-12);
}

TEST(SignalConditioner, ResistanceIsUnknownWithoutCurrent) {
    SignalConditioner c{ConditioningConfig{}};
    EXPECT_TRUE(std::isnan(c.resistance(0.0, 0.0)));       // 0/0 at 0 V
    EXPECT_TRUE(std::isnan(c.resistance(0.005, 0.0049)));  // 20 µA: below min_current_A
    EXPECT_TRUE(std::isnan(c.resistance(1.0, 1.2)));       // V_SMA > V_T: a broken divider
    EXPECT_FALSE(std::isnan(c.resistance(0.1, 0.08)));     // thesis calibration: 0.1 V, R1 = 20 Ω
}

TEST(SignalConditioner, DisplacementIsZeroedOnTheFirstSamples) {
    ConditioningConfig cfg;
    cfg.laserZeroSamples = 4;
    SignalConditioner c{cfg};
    const double v0Counts = c.counts(3.0, 1.0);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(c.condition(raw(0, 0, v0Counts + (i % 2 ? 1 : -1))).delta_meas_mm, 0, 0.2);
    EXPECT_TRUE(c.laserZeroed());
    EXPECT_NEAR(c.laserV0_V(), 3.0, 1e-12);
    // (4.1): δ = 25 (V_out − V0): +0.1 V is +2.5 mm.
    EXPECT_NEAR(c.condition(raw(0, 0, c.counts(3.1, 1.0))).delta_meas_mm, 2.5, 1e-9);
    c.restartLaserZero();
    EXPECT_NEAR(c.condition(raw(0, 0, c.counts(3.1, 1.0))).delta_meas_mm, 0.0, 1e-9);
}

TEST(SignalConditioner, UsesAFixedV0WhenConfigured) {
    ConditioningConfig cfg;
    cfg.laserZeroAtStart = false;
    cfg.laserV0_V = 1.0;
    SignalConditioner c{cfg};
    EXPECT_NEAR(c.condition(raw(0, 0, c.counts(2.0, 1.0))).delta_meas_mm, 25.0, 1e-9);
}

TEST(SignalConditioner, AReadingOnTheQuantisationFloorGivesNoResistance) {
    SignalConditioner c{ConditioningConfig{}};
    // 3 counts of V_T over 0 counts of V_SMA: 5.9 mA passes the current test, but R would be 0 ohm.
    EXPECT_TRUE(std::isnan(c.condition(raw(3, 0, 200)).R_meas_ohm));
    EXPECT_TRUE(std::isnan(c.condition(raw(4, 1, 200)).R_meas_ohm));
    EXPECT_FALSE(std::isnan(c.condition(raw(10, 8, 200)).R_meas_ohm));
}

TEST(SignalConditioner, ResistanceVarianceMatchesMonteCarloAndGrowsAsTheVoltageFalls) {
    ConditioningConfig cfg;
    cfg.channelNoise_V = 0.01;
    SignalConditioner c{cfg};
    EXPECT_TRUE(std::isnan(SignalConditioner{ConditioningConfig{}}.resistanceVariance(7.0, 5.6))); // noise unknown
    // Monte Carlo of (4.2) with Gaussian channel noise and the rounding of a 10-bit ADC.
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n(0.0, cfg.channelNoise_V);
    auto quantise = [&](double v) { return c.volts(std::floor(c.counts(v, 2.0) + 0.5), 2.0); };
    for (double VT : {7.0, 3.0}) {
        const double Vs = VT * 20.0 / 25.0; // a 20 ohm wire over R0 = 5 ohm
        double sum = 0, sum2 = 0;
        const int N = 40000;
        for (int i = 0; i < N; ++i) {
            const double R = c.resistance(quantise(VT + n(rng)), quantise(Vs + n(rng)));
            sum += R;
            sum2 += R * R;
        }
        const double var = sum2 / N - (sum / N) * (sum / N);
        EXPECT_NEAR(c.resistanceVariance(VT, Vs), var, 0.1 * var) << "V_T " << VT;
    }
    EXPECT_GT(c.resistanceVariance(3.0, 2.4), 4.0 * c.resistanceVariance(7.0, 5.6));
    EXPECT_TRUE(std::isfinite(c.condition(raw(700, 560, 200)).R_var_ohm2));
}

TEST(SignalConditioner, AResistanceTooUncertainToMeanAnythingIsDropped) {
    ConditioningConfig cfg;
    cfg.channelNoise_V = 0.01;
    SignalConditioner c{cfg};
    // 20 ohm over R0 = 5 ohm: at 0.5 V across both, V_T - V_SMA is 0.1 V, ~7 noise sd: sd(R) > 10 %.
    const RigSample low = c.condition(raw(c.counts(0.5, 2.0), c.counts(0.4, 2.0), 200));
    EXPECT_TRUE(std::isnan(low.R_meas_ohm));
    EXPECT_TRUE(std::isnan(low.R_var_ohm2));
    const RigSample high = c.condition(raw(c.counts(7.0, 2.0), c.counts(5.6, 2.0), 200));
    EXPECT_NEAR(high.R_meas_ohm, 20.0, 1e-9);
    EXPECT_LT(std::sqrt(high.R_var_ohm2), 0.05 * 20.0);
}

TEST(SignalConditioner, AveragedReadingVarianceMatchesMonteCarloOfTheFirmwaresAverage) {
    // n conversions, each rounded to a count with its own noise, summed, reported in tenths with
    // the firmware's own rounding (fw_oversample.h); the input anywhere between two ADC steps.
    // Without noise every conversion gives the same code: averaging keeps the whole 1/12 of the
    // quantisation (a bias, not a noise); with noise of 0.3 count and more it dithers it away.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> where(500.0, 501.0);
    for (double sd : {0.0, 0.1, 0.3, 1.0}) {
        for (int n : {1, 4, 16}) {
            std::normal_distribution<double> noise(0.0, sd > 0 ? sd : 1e-300);
            double mse = 0;
            const int trials = 40000;
            for (int k = 0; k < trials; ++k) {
                const double x = where(rng);
                int sum = 0;
                for (int i = 0; i < n; ++i) sum += int(std::floor(x + noise(rng) + 0.5));
                const double reading = n == 1 ? sum : smaAdcTenths(std::uint16_t(sum), std::uint8_t(n)) / 10.0;
                mse += (reading - x) * (reading - x) / trials;
            }
            EXPECT_NEAR(adcReadingVariance_counts2(sd, n), mse, 0.05 * mse) << "sd " << sd << " n " << n;
        }
    }
    EXPECT_GT(adcReadingVariance_counts2(0.0, 16), 0.08) << "no dither: no gain";
    EXPECT_LT(adcReadingVariance_counts2(1.0, 16), 1.1 * (1.0 + 1.0 / 12.0) / 16.0 + 0.01 / 12.0);
}

TEST(SignalConditioner, TheMeanOf16DitheredConversionsCutsTheResistanceVarianceSixteenfold) {
    ConditioningConfig cfg;
    cfg.channelNoise_V = 0.01; // the simulated rig: about one count at the ADC
    SignalConditioner c{cfg};
    const double one = c.resistanceVariance(7.0, 5.6), avg = c.resistanceVariance(7.0, 5.6, 16);
    EXPECT_NEAR(one / avg, 15.8, 0.3);
    RawSample r = raw(c.counts(7.0, 2.0), c.counts(5.6, 2.0), 200);
    r.adcAverages = 16;
    EXPECT_DOUBLE_EQ(c.condition(r).R_var_ohm2, avg) << "the sample's own n is used";
}
