// Each limit of the rig file on its own: voltage, current, estimated wire
// temperature (with hysteresis), and nonsense set-points.
#include <gtest/gtest.h>

#include <cmath>

#include "devices/rig/safety_limiter.h"
#include "model/material_params.h"

using namespace sma::dev;

namespace {
LimitsConfig limits() {
    LimitsConfig l;
    l.maxVoltage_V = 8.0;
    l.maxCurrent_A = 0.5;
    l.maxWireTemperature_C = 100.0;
    l.minWireResistance_ohm = 10.0;
    return l;
}
} // namespace

TEST(SafetyLimiter, PassesASetPointInsideAllLimits) {
    SafetyLimiter s(limits(), 5.0);
    const auto d = s.limit(5.0);
    EXPECT_DOUBLE_EQ(d.V_V, 5.0);
    EXPECT_FALSE(d.clamped);
}

TEST(SafetyLimiter, ClampsAboveTheVoltageLimitAndSaysWhich) {
    LimitsConfig l = limits();
    l.maxCurrent_A = 10;
    SafetyLimiter s(l, 5.0);
    const auto d = s.limit(12.0);
    EXPECT_DOUBLE_EQ(d.V_V, 8.0);
    EXPECT_TRUE(d.clamped);
    EXPECT_NE(d.reason.find("8.000 V limit"), std::string::npos) << d.reason;
}

TEST(SafetyLimiter, ClampsByCurrentWithTheWorstCaseUntilRIsMeasured) {
    SafetyLimiter s(limits(), 5.0);
    // Before any sample: 0.5 A · (10 Ω + 5 Ω) = 7.5 V.
    EXPECT_DOUBLE_EQ(s.limit(8.0).V_V, 7.5);
    // Measured 25 Ω: 0.5 A · 30 Ω = 15 V, so the voltage limit rules again.
    s.observe(0.01, 1.0, 5.0 / 6.0, 25.0);
    EXPECT_DOUBLE_EQ(s.limit(8.0).V_V, 8.0);
    // A hot wire at 11 Ω: 0.5 · 16 = 8 V; at 9 Ω: 7 V.
    s.observe(0.01, 1.0, 0.64, 9.0);
    const auto d = s.limit(8.0);
    EXPECT_DOUBLE_EQ(d.V_V, 7.0);
    EXPECT_NE(d.reason.find("A limit"), std::string::npos) << d.reason;
}

TEST(SafetyLimiter, TemperatureEstimateApproachesTheSteadyState) {
    LimitsConfig l = limits();
    l.maxWireTemperature_C = 1000;
    SafetyLimiter s(l, 5.0);
    // V_T 5 V, V_SMA 4 V: I = 0.2 A, P = 0.8 W → T = 25 + 0.8 / 0.023 ≈ 59.8 °C.
    for (int i = 0; i < 1000; ++i) s.observe(0.01, 5.0, 4.0, 20.0);
    EXPECT_NEAR(s.temperatureEstimate_C(), 25.0 + 0.8 / 0.023, 0.01);
    // Exact for any step: one 10 s step lands at the same place.
    SafetyLimiter t(l, 5.0);
    t.observe(10.0, 5.0, 4.0, 20.0);
    EXPECT_NEAR(t.temperatureEstimate_C(), s.temperatureEstimate_C(), 0.01);
}

TEST(SafetyLimiter, OverTemperatureCutsHeatingUntilTheWireCoolsByTheHysteresis) {
    LimitsConfig l = limits();
    l.maxWireTemperature_C = 50.0; // steady state at 0.8 W is ≈ 60 °C
    SafetyLimiter s(l, 5.0);
    int steps = 0;
    while (!s.overTemperature() && steps < 10000) {
        s.observe(0.01, 5.0, 4.0, 20.0);
        ++steps;
    }
    ASSERT_TRUE(s.overTemperature());
    auto d = s.limit(5.0);
    EXPECT_DOUBLE_EQ(d.V_V, 0.0);
    EXPECT_TRUE(d.clamped);
    EXPECT_NE(d.reason.find("temperature"), std::string::npos);
    // Cooling with no power: still latched until 45 °C.
    while (s.temperatureEstimate_C() > 46.0) {
        s.observe(0.01, 0.0, 0.0, NAN);
        ASSERT_TRUE(s.overTemperature());
    }
    while (s.temperatureEstimate_C() > 44.9) s.observe(0.01, 0.0, 0.0, NAN);
    EXPECT_FALSE(s.overTemperature());
    EXPECT_DOUBLE_EQ(s.limit(5.0).V_V, 5.0);
}

TEST(SafetyLimiter, NegativeOrInvalidSetPointsBecomeZero) {
    SafetyLimiter s(limits(), 5.0);
    EXPECT_DOUBLE_EQ(s.limit(-1.0).V_V, 0.0);
    EXPECT_TRUE(s.limit(-1.0).clamped);
    EXPECT_DOUBLE_EQ(s.limit(NAN).V_V, 0.0);
    EXPECT_DOUBLE_EQ(s.limit(INFINITY).V_V, 0.0);
    EXPECT_FALSE(s.limit(0.0).clamped);
}

TEST(SafetyLimiter, HoldsBackTheHeatingSoTheEstimateReachesTheLimitWithoutABlocksOvershoot) {
    // A wire near the limit may take only the power that brings the estimate to (just under) the
    // limit at the next decision; far from it, nothing is held back.
    LimitsConfig l;
    l.maxVoltage_V = 20.0;
    l.maxCurrent_A = 10.0;
    SafetyLimiter s(l, 5.0);
    s.setHorizon(0.05);
    s.observe(0.01, 1.0, 0.8, 20.0);  // R = 20 ohm measured
    EXPECT_FALSE(s.limit(10.0).clamped) << s.limit(10.0).reason;
    // Heat the estimate to 140 °C at constant power, then ask for full power.
    for (int i = 0; i < 4000 && s.temperatureEstimate_C() < 140.0; ++i) s.observe(0.001, 10.0, 8.0, 20.0);
    ASSERT_GE(s.temperatureEstimate_C(), 140.0);
    ASSERT_FALSE(s.overTemperature());
    const LimitDecision d = s.limit(20.0);
    EXPECT_TRUE(d.clamped);
    EXPECT_NE(d.reason.find("held back"), std::string::npos) << d.reason;
    EXPECT_GT(d.V_V, 0.0);
    EXPECT_LT(d.V_V, 20.0);
    // Applied for one horizon, that voltage brings the estimate to just under the limit.
    SafetyLimiter copy = s;
    const double Vw = d.V_V * 20.0 / 25.0;
    for (int i = 0; i < 50; ++i) copy.observe(0.001, d.V_V, Vw, 20.0);
    EXPECT_LT(copy.temperatureEstimate_C(), l.maxWireTemperature_C);
    EXPECT_GT(copy.temperatureEstimate_C(), l.maxWireTemperature_C - 3.0);
}

TEST(SafetyLimiter, ActsOnTheFiltersUpperBoundWhenItIsTheHigher) {
    LimitsConfig l;
    SafetyLimiter s(l, 5.0);
    s.observe(0.01, 1.0, 0.8, 20.0);
    EXPECT_FALSE(s.overTemperature());
    s.setFilterUpperBound(l.maxWireTemperature_C + 1.0);
    EXPECT_TRUE(s.overTemperature());
    EXPECT_DOUBLE_EQ(s.limit(5.0).V_V, 0.0);
    s.setFilterUpperBound(NAN);  // the filter stopped: the rig's own estimate again
    EXPECT_FALSE(s.overTemperature());
}

TEST(SafetyLimiter, TheWireModelOfTheBeamHeatsFasterThanTheFixedSpringDefault) {
    // The beam's 90 mm wire has a third of the spring wire's heat capacity: at the same power its
    // estimate rises about three times as fast (the fixed default would let it overheat).
    const sma::MaterialParams p = sma::loadParams("thesis-table-6.1");
    LimitsConfig beam;
    beam.thermal.wire = wireThermalModel(p, sma::SystemKind::Beam);
    LimitsConfig fixed;
    SafetyLimiter a(beam, 5.0), b(fixed, 5.0);
    for (int i = 0; i < 100; ++i) {
        a.observe(0.001, 6.0, 3.0, 5.0);  // 1.8 W
        b.observe(0.001, 6.0, 3.0, 5.0);
    }
    const double riseBeam = a.temperatureEstimate_C() - beam.thermal.wire->ambient_C;
    const double riseFixed = b.temperatureEstimate_C() - fixed.thermal.ambient_C;
    EXPECT_GT(riseBeam, 2.0 * riseFixed) << riseBeam << " vs " << riseFixed;
}
