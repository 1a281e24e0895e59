// Every waveform type's V(t) at known times, the clamp, and the duration.
#include "waveform/waveform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

using sma::Waveform;

namespace {
Waveform wave(const char* json) { return Waveform::fromJson(sma::json::parse(json)); }
constexpr double kTol = 1e-12;
} // namespace

TEST(WaveformShapes, ConstantHoldsItsLevel) {
    Waveform w = wave(R"({"type": "constant", "level_V": 3.3, "duration_s": 10})");
    EXPECT_EQ(w.voltage(0), 3.3);
    EXPECT_EQ(w.voltage(5), 3.3);
    EXPECT_EQ(w.voltage(10), 3.3);
    EXPECT_EQ(w.duration_s(), 10);
    EXPECT_EQ(w.vmax_V(), sma::kSupplyMax_V); // default Vmax is the supply's range
    EXPECT_EQ(w.type(), "constant");
}

TEST(WaveformShapes, SquareStartsHighForDutyTimesPeriod) {
    Waveform w = wave(R"({"type": "square", "low_V": 1, "high_V": 6.2, "period_s": 10, "duty": 0.3,
                          "duration_s": 60})");
    EXPECT_EQ(w.voltage(0), 6.2);
    EXPECT_EQ(w.voltage(2.999), 6.2);
    EXPECT_EQ(w.voltage(3.0), 1.0);
    EXPECT_EQ(w.voltage(9.999), 1.0);
    EXPECT_EQ(w.voltage(10.0), 6.2);
    EXPECT_EQ(w.voltage(52.5), 6.2);
    EXPECT_EQ(w.voltage(55.0), 1.0);
}

TEST(WaveformShapes, SquareDelayHoldsLowBeforeTheFirstEdge) {
    Waveform w = wave(R"({"type": "square", "high_V": 5, "period_s": 4, "delay_s": 3, "duration_s": 20})");
    EXPECT_EQ(w.voltage(0), 0.0); // low_V defaults to 0
    EXPECT_EQ(w.voltage(2.99), 0.0);
    EXPECT_EQ(w.voltage(3.0), 5.0);
    EXPECT_EQ(w.voltage(4.99), 5.0); // duty defaults to 0.5
    EXPECT_EQ(w.voltage(5.0), 0.0);
    EXPECT_EQ(w.voltage(7.0), 5.0);
}

TEST(WaveformShapes, SquareWithDutyZeroOrOneIsFlat) {
    Waveform off = wave(R"({"type": "square", "low_V": 1, "high_V": 5, "period_s": 2, "duty": 0, "duration_s": 9})");
    Waveform on = wave(R"({"type": "square", "low_V": 1, "high_V": 5, "period_s": 2, "duty": 1, "duration_s": 9})");
    for (double t = 0; t <= 9; t += 0.25) {
        EXPECT_EQ(off.voltage(t), 1.0) << t;
        EXPECT_EQ(on.voltage(t), 5.0) << t;
    }
}

TEST(WaveformShapes, SineHasOffsetAmplitudeFrequencyAndPhase) {
    Waveform w = wave(R"({"type": "sine", "offset_V": 3.8, "amplitude_V": 2.7, "frequency_Hz": 0.1,
                          "duration_s": 60})");
    EXPECT_NEAR(w.voltage(0), 3.8, kTol);
    EXPECT_NEAR(w.voltage(2.5), 6.5, kTol);
    EXPECT_NEAR(w.voltage(5), 3.8, 1e-9);
    EXPECT_NEAR(w.voltage(7.5), 1.1, kTol);
    Waveform shifted = wave(R"({"type": "sine", "offset_V": 3, "amplitude_V": 2, "frequency_Hz": 0.5,
                                "phase_deg": 90, "duration_s": 10})");
    EXPECT_NEAR(shifted.voltage(0), 5.0, kTol); // sin(90 deg) = 1
    EXPECT_NEAR(shifted.voltage(1), 1.0, kTol);
}

TEST(WaveformShapes, DecayingSineFollowsFig412aFormula) {
    Waveform w = wave(R"({"type": "decaying-sine", "offset_V": 3.5, "amplitude_V": 3.5, "decay_s": 40,
                          "frequency_Hz": 0.1, "phase_deg": -90, "duration_s": 60})");
    EXPECT_NEAR(w.voltage(0), 0.0, kTol);
    for (double t : {1.0, 5.0, 12.3, 25.0, 47.0}) {
        const double expected =
            3.5 + 3.5 * std::exp(-t / 40.0) * std::sin(2 * std::numbers::pi * 0.1 * t - std::numbers::pi / 2);
        EXPECT_NEAR(w.voltage(t), expected, kTol) << t;
    }
    EXPECT_NEAR(w.voltage(5), 3.5 + 3.5 * std::exp(-5.0 / 40.0), kTol); // crest of the first cycle
    EXPECT_NEAR(w.voltage(15), 3.5 + 3.5 * std::exp(-15.0 / 40.0), kTol);
}

TEST(WaveformShapes, TriangleRisesInFirstHalfAndFallsInSecond) {
    Waveform w = wave(R"({"type": "triangle", "low_V": 1, "high_V": 5, "period_s": 8, "duration_s": 24})");
    EXPECT_NEAR(w.voltage(0), 1.0, kTol);
    EXPECT_NEAR(w.voltage(2), 3.0, kTol);
    EXPECT_NEAR(w.voltage(4), 5.0, kTol);
    EXPECT_NEAR(w.voltage(6), 3.0, kTol);
    EXPECT_NEAR(w.voltage(7.9), 1.1, 1e-9);
    EXPECT_NEAR(w.voltage(8), 1.0, kTol);
    EXPECT_NEAR(w.voltage(20), 5.0, kTol);
}

TEST(WaveformShapes, RampGoesLinearlyThenHolds) {
    Waveform w = wave(R"({"type": "ramp", "from_V": 2, "to_V": 7, "ramp_s": 10, "duration_s": 30})");
    EXPECT_NEAR(w.voltage(0), 2.0, kTol);
    EXPECT_NEAR(w.voltage(4), 4.0, kTol);
    EXPECT_NEAR(w.voltage(10), 7.0, kTol);
    EXPECT_NEAR(w.voltage(25), 7.0, kTol);
    Waveform down = wave(R"({"type": "ramp", "from_V": 7, "to_V": 0, "ramp_s": 7, "duration_s": 10})");
    EXPECT_NEAR(down.voltage(3), 4.0, kTol);
    Waveform step = wave(R"({"type": "ramp", "from_V": 1, "to_V": 4, "ramp_s": 0, "duration_s": 10})");
    EXPECT_EQ(step.voltage(0), 4.0); // ramp_s 0 is a step
}

TEST(WaveformShapes, PwlInterpolatesAndHoldsTheLastValue) {
    Waveform w = wave(R"({"type": "pwl", "points": [[0, 0], [8, 7], [11, 7], [19, 0]], "duration_s": 30})");
    EXPECT_NEAR(w.voltage(0), 0.0, kTol);
    EXPECT_NEAR(w.voltage(4), 3.5, kTol);
    EXPECT_NEAR(w.voltage(8), 7.0, kTol);
    EXPECT_NEAR(w.voltage(9.5), 7.0, kTol);
    EXPECT_NEAR(w.voltage(15), 3.5, kTol);
    EXPECT_NEAR(w.voltage(19), 0.0, kTol);
    Waveform hold = wave(R"({"type": "pwl", "points": [[2, 1], [4, 3]], "duration_s": 10})");
    EXPECT_NEAR(hold.voltage(0), 1.0, kTol); // holds the first value before the first point
    EXPECT_NEAR(hold.voltage(3), 2.0, kTol);
    EXPECT_NEAR(hold.voltage(9), 3.0, kTol); // and the last one after the last point
}

TEST(WaveformShapes, PwlWithoutDurationEndsAtItsLastPoint) {
    Waveform w = wave(R"({"type": "pwl", "points": [[0, 1], [12.5, 2]]})");
    EXPECT_EQ(w.duration_s(), 12.5);
}

TEST(WaveformShapes, ClampsToZeroAndVmax) {
    Waveform w = wave(R"({"type": "sine", "offset_V": 2, "amplitude_V": 10, "frequency_Hz": 0.25,
                          "duration_s": 8, "Vmax_V": 9})");
    EXPECT_EQ(w.voltage(1), 9.0); // 12 V asked, Vmax 9
    EXPECT_EQ(w.voltage(3), 0.0); // -8 V asked, the supply cannot go below 0
    EXPECT_NEAR(w.voltage(0), 2.0, kTol);
    Waveform c = wave(R"({"type": "constant", "level_V": 25, "duration_s": 1})");
    EXPECT_EQ(c.voltage(0.5), sma::kSupplyMax_V);
    Waveform neg = wave(R"({"type": "constant", "level_V": -1, "duration_s": 1})");
    EXPECT_EQ(neg.voltage(0.5), 0.0);
}

TEST(WaveformShapes, IsZeroOutsideItsDurationAndForNaN) {
    Waveform w = wave(R"({"type": "constant", "level_V": 5, "duration_s": 10})");
    EXPECT_EQ(w.voltage(-0.001), 0.0);
    EXPECT_EQ(w.voltage(10.001), 0.0);
    EXPECT_EQ(w.voltage(std::numeric_limits<double>::quiet_NaN()), 0.0);
    EXPECT_EQ(w.voltage(std::numeric_limits<double>::infinity()), 0.0);
    EXPECT_EQ(Waveform().voltage(0), 0.0);
    EXPECT_EQ(Waveform().duration_s(), 0.0);
}

TEST(WaveformShapes, SampleCoversZeroToDurationInclusive) {
    Waveform w = wave(R"({"type": "ramp", "from_V": 0, "to_V": 10, "ramp_s": 10, "duration_s": 10})");
    auto s = w.sample(0.1);
    ASSERT_EQ(s.size(), 101u);
    EXPECT_EQ(s.front().first, 0.0);
    EXPECT_EQ(s.back().first, 10.0);
    EXPECT_NEAR(s[37].first, 3.7, 1e-12);
    EXPECT_NEAR(s[37].second, 3.7, 1e-12);
    auto uneven = w.sample(3);
    ASSERT_EQ(uneven.size(), 5u); // 0 3 6 9 and the end point
    EXPECT_EQ(uneven.back().first, 10.0);
    EXPECT_THROW(w.sample(0), sma::WaveformError);
    EXPECT_THROW(w.sample(-1), sma::WaveformError);
    EXPECT_THROW(w.sample(1e-9), sma::WaveformError); // 10^10 samples
}

TEST(WaveformShapes, CopiesShareTheTableAndEvaluateTheSame) {
    Waveform a = Waveform::pwl({{0, 0}, {10, 5}}, 10, 8);
    Waveform b = a;
    EXPECT_EQ(&a.points(), &b.points());
    EXPECT_EQ(b.voltage(4), 2.0);
    EXPECT_EQ(b.vmax_V(), 8.0);
    b.setName("copy");
    EXPECT_EQ(a.name(), "pwl");
}

TEST(WaveformShapes, FactoriesValidateLikeJson) {
    EXPECT_EQ(Waveform::constant(4, 2).voltage(1), 4.0);
    EXPECT_THROW(Waveform::constant(4, 0), sma::WaveformError);
    EXPECT_THROW(Waveform::pwl({{0, 0}, {0, 1}}, 5), sma::WaveformError);
    EXPECT_THROW(Waveform::pwl({}, 5), sma::WaveformError);
}

TEST(WaveformShapes, ParametersListTheTypeFieldsInOrder) {
    Waveform w = wave(R"({"type": "square", "high_V": 6.2, "period_s": 10, "duration_s": 60})");
    auto p = w.parameters();
    ASSERT_EQ(p.size(), 5u);
    EXPECT_EQ(p[0], (std::pair<std::string, double>("low_V", 0.0)));
    EXPECT_EQ(p[1], (std::pair<std::string, double>("high_V", 6.2)));
    EXPECT_EQ(p[3], (std::pair<std::string, double>("duty", 0.5)));
}
