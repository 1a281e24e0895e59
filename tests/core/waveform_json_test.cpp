// Waveform JSON: round trips and a validation message naming the field for every mistake.
#include "waveform/waveform.h"

#include <gtest/gtest.h>

using sma::Waveform;
using sma::WaveformError;

namespace {

Waveform wave(const std::string& json) { return Waveform::fromJson(sma::json::parse(json)); }

std::string errorOf(const std::string& json) {
    try {
        wave(json);
    } catch (const WaveformError& e) {
        return e.what();
    }
    ADD_FAILURE() << "accepted: " << json;
    return {};
}

} // namespace

class WaveformJsonRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(WaveformJsonRoundTrip, ToJsonThenFromJsonGivesTheSameVoltages) {
    const Waveform a = wave(GetParam());
    const sma::json::Value j = a.toJson();
    const Waveform b = Waveform::fromJson(sma::json::parse(sma::json::dump(j)));
    EXPECT_EQ(b.type(), a.type());
    EXPECT_EQ(b.name(), a.name());
    EXPECT_EQ(b.description(), a.description());
    EXPECT_EQ(b.duration_s(), a.duration_s());
    EXPECT_EQ(b.vmax_V(), a.vmax_V());
    EXPECT_EQ(b.toJson(), j);
    for (double t = -1; t <= a.duration_s() + 1; t += 0.037) EXPECT_EQ(b.voltage(t), a.voltage(t)) << t;
}

INSTANTIATE_TEST_SUITE_P(
    EveryType, WaveformJsonRoundTrip,
    ::testing::Values(
        R"({"type": "constant", "level_V": 2.2, "duration_s": 5, "name": "c", "description": "d"})",
        R"({"type": "square", "low_V": 0.5, "high_V": 6.2, "period_s": 3, "duty": 0.25, "delay_s": 1.5,
            "duration_s": 20, "Vmax_V": 10})",
        R"({"type": "sine", "offset_V": 3.8, "amplitude_V": 2.7, "frequency_Hz": 0.1, "phase_deg": 33,
            "duration_s": 30})",
        R"({"type": "decaying-sine", "offset_V": 3.5, "amplitude_V": 3.5, "decay_s": 40,
            "frequency_Hz": 0.1, "phase_deg": -90, "duration_s": 60, "Vmax_V": 6})",
        R"({"type": "triangle", "low_V": 1, "high_V": 4, "period_s": 7, "duration_s": 15})",
        R"({"type": "ramp", "from_V": 7, "to_V": 1, "ramp_s": 4.4, "duration_s": 9})",
        R"({"type": "pwl", "points": [[0, 0], [8, 7], [11, 7], [19, 0]], "duration_s": 30, "name": "p"})"));

TEST(WaveformJson, ToJsonWritesTypeCommonAndAllTypeFields) {
    const auto j = wave(R"({"type": "square", "high_V": 6.2, "period_s": 10, "duration_s": 60})").toJson();
    EXPECT_EQ(sma::json::dump(j, -1), R"({"type":"square","name":"square","duration_s":60,"Vmax_V":20,"across":"wire",)"
                                      R"("low_V":0,"high_V":6.2,"period_s":10,"duty":0.5,"delay_s":0})");
}

TEST(WaveformJson, NameDefaultsToTheType) {
    EXPECT_EQ(wave(R"({"type": "ramp", "to_V": 1, "ramp_s": 1, "duration_s": 2})").name(), "ramp");
    EXPECT_EQ(wave(R"({"type": "ramp", "to_V": 1, "ramp_s": 1, "duration_s": 2, "name": "r1"})").name(), "r1");
}

struct BadWaveform {
    const char* json;
    const char* message;
};

class WaveformJsonErrors : public ::testing::TestWithParam<BadWaveform> {};

TEST_P(WaveformJsonErrors, NameTheFieldAndTheValue) { EXPECT_EQ(errorOf(GetParam().json), GetParam().message); }

INSTANTIATE_TEST_SUITE_P(
    EveryMistake, WaveformJsonErrors,
    ::testing::Values(
        BadWaveform{R"([1])", "a waveform must be a JSON object, got an array"},
        BadWaveform{R"({"duration_s": 1})",
                    "waveform: missing field 'type' (one of: constant, square, sine, decaying-sine, triangle, "
                    "ramp, pwl, csv)"},
        BadWaveform{R"({"type": 3})", "type must be a string, got a number"},
        BadWaveform{R"({"type": "saw"})",
                    "type: unknown waveform type 'saw' (one of: constant, square, sine, decaying-sine, triangle, "
                    "ramp, pwl, csv)"},
        BadWaveform{R"({"type": "square", "high_V": 6, "period_s": 1, "dutty": 0.5, "duration_s": 1})",
                    "square.dutty: unknown field (fields of square: low_V, high_V, period_s, duty, delay_s; "
                    "common: type, name, description, duration_s, Vmax_V, across)"},
        BadWaveform{R"({"type": "constant", "level_V": 1})", "constant.duration_s: missing required field"},
        BadWaveform{R"({"type": "constant", "level_V": 1, "duration_s": 0})",
                    "constant.duration_s must be in (0, 86400.0] s, got 0.0"},
        BadWaveform{R"({"type": "constant", "level_V": 1, "duration_s": 1e6})",
                    "constant.duration_s must be in (0, 86400.0] s, got 1e+06"},
        BadWaveform{R"({"type": "constant", "level_V": 1, "duration_s": "10"})",
                    "constant.duration_s must be a number, got a string"},
        BadWaveform{R"({"type": "constant", "level_V": 1, "duration_s": 1, "Vmax_V": 30})",
                    "constant.Vmax_V must be in (0, 20.0] V (the supply's range), got 30.0"},
        BadWaveform{R"({"type": "constant", "level_V": 1, "duration_s": 1, "Vmax_V": -2})",
                    "constant.Vmax_V must be in (0, 20.0] V (the supply's range), got -2.0"},
        BadWaveform{R"({"type": "constant", "level_V": 1, "duration_s": 1, "name": 5})",
                    "constant.name must be a string, got a number"},
        BadWaveform{R"({"type": "constant", "level_V": 1, "duration_s": 1, "description": null})",
                    "constant.description must be a string, got null"},
        BadWaveform{R"({"type": "constant", "duration_s": 1})", "constant.level_V: missing required field"},
        BadWaveform{R"({"type": "constant", "level_V": true, "duration_s": 1})",
                    "constant.level_V must be a number, got a bool"},
        BadWaveform{R"({"type": "square", "period_s": 1, "duration_s": 1})", "square.high_V: missing required field"},
        BadWaveform{R"({"type": "square", "high_V": 6, "period_s": 1, "duty": 1.5, "duration_s": 1})",
                    "square.duty must be in [0, 1], got 1.5"},
        BadWaveform{R"({"type": "square", "high_V": 6, "period_s": 0, "duration_s": 1})",
                    "square.period_s must be > 0, got 0.0"},
        BadWaveform{R"({"type": "square", "high_V": 6, "period_s": 1, "delay_s": -1, "duration_s": 1})",
                    "square.delay_s must be >= 0, got -1.0"},
        BadWaveform{R"({"type": "sine", "amplitude_V": 1, "frequency_Hz": -0.1, "duration_s": 1})",
                    "sine.frequency_Hz must be > 0, got -0.1"},
        BadWaveform{R"({"type": "sine", "frequency_Hz": 0.1, "duration_s": 1})",
                    "sine.amplitude_V: missing required field"},
        BadWaveform{R"({"type": "sine", "amplitude_V": 1, "frequency_Hz": 1, "phase_deg": [], "duration_s": 1})",
                    "sine.phase_deg must be a number, got an array"},
        BadWaveform{R"({"type": "decaying-sine", "amplitude_V": 1, "decay_s": 0, "frequency_Hz": 1, "duration_s": 1})",
                    "decaying-sine.decay_s must be > 0, got 0.0"},
        BadWaveform{R"({"type": "triangle", "high_V": 1, "period_s": -3, "duration_s": 1})",
                    "triangle.period_s must be > 0, got -3.0"},
        BadWaveform{R"({"type": "ramp", "to_V": 1, "ramp_s": -1, "duration_s": 1})",
                    "ramp.ramp_s must be >= 0, got -1.0"},
        BadWaveform{R"({"type": "pwl", "duration_s": 1})", "pwl.points: missing required field"},
        BadWaveform{R"({"type": "pwl", "points": {}, "duration_s": 1})",
                    "pwl.points must be an array of [t_s, V], got an object"},
        BadWaveform{R"({"type": "pwl", "points": [], "duration_s": 1})",
                    "pwl.points must hold at least one [t_s, V] point"},
        BadWaveform{R"({"type": "pwl", "points": [[0, 1], [1]], "duration_s": 1})",
                    "pwl.points[1] must be [t_s, V] (two numbers), got [1]"},
        BadWaveform{R"({"type": "pwl", "points": [[0, "1"]], "duration_s": 1})",
                    "pwl.points[0] must be [t_s, V] (two numbers), got [0,\"1\"]"},
        BadWaveform{R"({"type": "pwl", "points": [[0, 0], [3, 1], [2.5, 2]], "duration_s": 5})",
                    "pwl.points[2]: time 2.5 is not after previous time 3.0"},
        BadWaveform{R"({"type": "pwl", "points": [[-1, 0], [3, 1]], "duration_s": 5})",
                    "pwl.points[0]: time -1.0 is negative"},
        BadWaveform{R"({"type": "pwl", "points": [[0, 0]]})", "pwl.duration_s must be in (0, 86400.0] s, got 0.0"},
        BadWaveform{R"({"type": "csv"})", "csv.file: missing required field"},
        BadWaveform{R"({"type": "csv", "file": 1})", "csv.file must be a string, got a number"},
        BadWaveform{R"({"type": "csv", "file": "w.csv", "duration_s": 3})",
                    "csv.duration_s: unknown field (fields of csv: file; common: type, name, description, "
                    "Vmax_V, across)"}));

TEST(WaveformJson, PhysicallyImpossibleFieldsAreRefusedNamingTheRange) {
    auto error = [](const std::string& text) {
        try {
            sma::Waveform::fromJson(sma::json::parse(text));
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_EQ(error(R"({"type": "sine", "amplitude_V": 2, "frequency_Hz": 1e300, "duration_s": 10})"),
              "sine.frequency_Hz must be at most 1000 Hz, got 1e+300");
    EXPECT_EQ(error(R"({"type": "square", "high_V": 1e308, "period_s": 2, "duration_s": 10})"),
              "square.high_V must be within ±100 V, got 1e+308");
    EXPECT_EQ(error(R"({"type": "square", "high_V": 5, "period_s": 1e9, "duration_s": 10})"),
              "square.period_s must be at most 86400 s, got 1e+09");
    EXPECT_NE(error(R"({"type": "pwl", "points": [[0, 0], [1, 1e6]]})").find("pwl.points[1]: voltage 1e+06 must be within ±100 V"),
              std::string::npos);
}
