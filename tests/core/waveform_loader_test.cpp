// The builtin waveforms and loadWaveform's dispatch on what the operator typed.
#include "waveform/waveform_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using sma::Waveform;
using sma::WaveformError;
namespace fs = std::filesystem;

namespace {

double peak(const Waveform& w) {
    double p = 0;
    for (const auto& [t, v] : w.sample(0.001)) p = std::max(p, v);
    return p;
}

struct Builtin {
    const char* name;
    const char* type;
    double duration_s;
    double peak_V;
};

} // namespace

class BuiltinWaveforms : public ::testing::TestWithParam<Builtin> {};

TEST_P(BuiltinWaveforms, LoadWithTheDocumentedTypePeakAndDuration) {
    const Builtin& b = GetParam();
    const Waveform w = sma::loadWaveform(b.name);
    EXPECT_EQ(w.name(), b.name);
    EXPECT_EQ(w.type(), b.type);
    EXPECT_EQ(w.duration_s(), b.duration_s);
    EXPECT_EQ(w.vmax_V(), 10.0);
    EXPECT_NEAR(peak(w), b.peak_V, 1e-4);
    EXPECT_FALSE(w.description().empty());
    EXPECT_EQ(w.voltage(w.duration_s() + 1), 0.0);
}

// Peaks: the pwl and square levels are the thesis's; the sine is 3.8 + 2.7; the
// decaying sine's crest is 3.5 + 3.5 max e^(-t/40)(-cos 0.2 pi t), just before t = 5 s.
INSTANTIATE_TEST_SUITE_P(All, BuiltinWaveforms,
                         ::testing::Values(Builtin{"thesis-full", "pwl", 30, 7.0},
                                           Builtin{"thesis-partial", "pwl", 80, 7.0},
                                           Builtin{"thesis-decaying", "decaying-sine", 60, 6.59118},
                                           Builtin{"sine-0.1Hz", "sine", 60, 6.5},
                                           Builtin{"square-10s", "square", 60, 6.2},
                                           Builtin{"square-5s", "square", 60, 6.2},
                                           Builtin{"square-2s", "square", 30, 6.2}),
                         [](const auto& paramInfo) {  // "info" is the macro's own parameter
                             std::string n = paramInfo.param.name;
                             for (char& c : n)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

TEST(BuiltinWaveformNames, ListsExactlyTheSevenBuiltinsSorted) {
    EXPECT_EQ(sma::builtinWaveformNames(),
              (std::vector<std::string>{"sine-0.1Hz", "square-10s", "square-2s", "square-5s", "thesis-decaying",
                                        "thesis-full", "thesis-partial"}));
}

TEST(BuiltinWaveformValues, ThesisFullMatchesFig37Timing) {
    const Waveform w = sma::loadWaveform("thesis-full");
    EXPECT_DOUBLE_EQ(w.voltage(4), 3.5);
    EXPECT_EQ(w.voltage(9.5), 7.0);
    EXPECT_DOUBLE_EQ(w.voltage(15), 3.5);
    EXPECT_EQ(w.voltage(25), 0.0);
}

TEST(BuiltinWaveformValues, ThesisPartialHoldsAt39Volts) {
    const Waveform w = sma::loadWaveform("thesis-partial");
    EXPECT_EQ(w.voltage(30), 3.9);
    EXPECT_EQ(w.voltage(50), 7.0);
    EXPECT_EQ(w.voltage(70), 0.0);
}

TEST(BuiltinWaveformValues, SquaresSwitchAtHalfPeriod) {
    EXPECT_EQ(sma::loadWaveform("square-10s").voltage(4.9), 6.2);
    EXPECT_EQ(sma::loadWaveform("square-10s").voltage(5.1), 0.0);
    EXPECT_EQ(sma::loadWaveform("square-5s").voltage(2.6), 0.0);
    EXPECT_EQ(sma::loadWaveform("square-2s").voltage(2.5), 6.2);
}

TEST(BuiltinWaveformValues, DecayingSineStartsAtZero) {
    EXPECT_NEAR(sma::loadWaveform("thesis-decaying").voltage(0), 0.0, 1e-12);
}

TEST(LoadWaveform, UnknownNameListsTheBuiltins) {
    try {
        sma::loadWaveform("thesis-ful");
        FAIL();
    } catch (const WaveformError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("unknown waveform 'thesis-ful'"), std::string::npos) << msg;
        for (const auto& n : sma::builtinWaveformNames()) EXPECT_NE(msg.find(n), std::string::npos) << n;
    }
    EXPECT_THROW(sma::loadWaveform(""), WaveformError);
    EXPECT_THROW(sma::builtinWaveform("nope"), WaveformError);
}

TEST(LoadWaveform, LoadsJsonFilesNamedAfterTheFileByDefault) {
    const fs::path dir = fs::temp_directory_path() / ("sma_wfload_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string path = (dir / "my-step.json").string();
    std::ofstream(path) << R"({"type": "square", "high_V": 4, "period_s": 2, "duration_s": 10})";
    const Waveform w = sma::loadWaveform(path);
    EXPECT_EQ(w.name(), "my-step");
    EXPECT_EQ(w.voltage(0.5), 4.0);

    // A file without the .json extension is still read as JSON when it exists.
    const std::string bare = (dir / "wave").string();
    std::ofstream(bare) << R"({"type": "constant", "level_V": 1, "duration_s": 1, "name": "bare"})";
    EXPECT_EQ(sma::loadWaveform(bare).name(), "bare");
    fs::remove_all(dir);
}

TEST(LoadWaveform, JsonErrorsNameTheFileAndLineOrField) {
    const fs::path dir = fs::temp_directory_path() / ("sma_wfload_err_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string syntax = (dir / "syntax.json").string();
    std::ofstream(syntax) << "{\n  \"type\": \"sine\"\n  \"amplitude_V\": 1\n}";
    try {
        sma::loadWaveform(syntax);
        FAIL();
    } catch (const sma::json::ParseError& e) {
        EXPECT_EQ(std::string(e.what()), syntax + ":3:3: expected ',' or '}' after object member, got character '\"'");
    }
    const std::string field = (dir / "field.json").string();
    std::ofstream(field) << R"({"type": "square", "high_V": 6, "period_s": 1, "duty": 1.5, "duration_s": 1})";
    try {
        sma::loadWaveform(field);
        FAIL();
    } catch (const WaveformError& e) {
        EXPECT_EQ(std::string(e.what()), field + ": square.duty must be in [0, 1], got 1.5");
    }
    EXPECT_THROW(sma::loadWaveform((dir / "absent.json").string()), std::runtime_error);
    EXPECT_THROW(sma::loadWaveform((dir / "absent.csv").string()), WaveformError);
    fs::remove_all(dir);
}
