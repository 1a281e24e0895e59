// CSV voltage tables: the format, and malformed files named by file and line.
#include "waveform/waveform_csv.h"
#include "waveform/waveform_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using sma::Waveform;
using sma::WaveformError;
namespace fs = std::filesystem;

namespace {

std::string csvError(const std::string& text) {
    try {
        sma::parseWaveformCsv(text, "wave.csv");
    } catch (const WaveformError& e) {
        return e.what();
    }
    ADD_FAILURE() << "accepted: " << text;
    return {};
}

struct ScratchDir {
    fs::path path;
    ScratchDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path = fs::temp_directory_path() / ("sma_wfcsv_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~ScratchDir() { fs::remove_all(path); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(path / name, std::ios::binary) << text;
        return (path / name).string();
    }
};

} // namespace

TEST(WaveformCsv, ParsesHeaderAndRows) {
    auto pts = sma::parseWaveformCsv("t_s,V\n0,0\n8,7\n11.5, 7\n19,0\n", "w.csv");
    ASSERT_EQ(pts.size(), 4u);
    EXPECT_EQ(pts[2], (Waveform::Point{11.5, 7.0}));
}

TEST(WaveformCsv, AcceptsCrlfBomBlankLinesAndScientificNumbers) {
    auto pts = sma::parseWaveformCsv("\xEF\xBB\xBFt_s, V\r\n\r\n0,1e0\r\n2.5e1,+3.25\r\n\r\n", "w.csv");
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[1], (Waveform::Point{25.0, 3.25}));
}

TEST(WaveformCsv, RejectsAnEmptyFile) {
    EXPECT_EQ(csvError(""), "wave.csv: the file is empty (expected the header 't_s,V')");
    EXPECT_EQ(csvError("\n\n  \n"), "wave.csv: the file is empty (expected the header 't_s,V')");
}

TEST(WaveformCsv, RejectsAMissingHeader) {
    EXPECT_EQ(csvError("0,0\n1,2\n"), "wave.csv:1: expected the header 't_s,V', got '0,0'");
    EXPECT_EQ(csvError("\ntime,volts\n1,2\n"), "wave.csv:2: expected the header 't_s,V', got 'time,volts'");
}

TEST(WaveformCsv, RejectsAHeaderWithoutRows) {
    EXPECT_EQ(csvError("t_s,V\n"), "wave.csv: no data rows after the header 't_s,V'");
}

TEST(WaveformCsv, RejectsNonNumericFields) {
    EXPECT_EQ(csvError("t_s,V\n0,0\n1,abc\n"), "wave.csv:3: voltage 'abc' is not a finite number");
    EXPECT_EQ(csvError("t_s,V\n0,0\nx1,2\n"), "wave.csv:3: time 'x1' is not a finite number");
    EXPECT_EQ(csvError("t_s,V\n0,0\n1,2V\n"), "wave.csv:3: voltage '2V' is not a finite number");
    EXPECT_EQ(csvError("t_s,V\n0,0\n1,\n"), "wave.csv:3: voltage '' is not a finite number");
    EXPECT_EQ(csvError("t_s,V\n0,0\n1,nan\n"), "wave.csv:3: voltage 'nan' is not a finite number");
    EXPECT_EQ(csvError("t_s,V\n0,0\n1,2;5\n"), "wave.csv:3: voltage '2;5' is not a finite number");
}

TEST(WaveformCsv, RejectsWrongColumnCounts) {
    EXPECT_EQ(csvError("t_s,V\n0,0\n5\n"), "wave.csv:3: expected 2 columns 'time,voltage', got 1");
    EXPECT_EQ(csvError("t_s,V\n0,0,1\n"), "wave.csv:2: expected 2 columns 'time,voltage', got 3");
    EXPECT_EQ(csvError("t_s,V\n0,0\n1,2,5\n"), "wave.csv:3: expected 2 columns 'time,voltage', got 3");
}

TEST(WaveformCsv, RejectsTimesThatDoNotAscend) {
    EXPECT_EQ(csvError("t_s,V\n0,0\n1,1\n\n3,2\n4,1\n5,0\n2.5,1\n"),
              "wave.csv:8: time 2.5 is not after previous time 5.0");
    EXPECT_EQ(csvError("t_s,V\n0,0\n1,1\n1,2\n"), "wave.csv:4: time 1.0 is not after previous time 1.0");
    EXPECT_EQ(csvError("t_s,V\n-1,0\n1,1\n"), "wave.csv:2: time -1.0 is negative");
}

TEST(WaveformCsv, RejectsAZeroDuration) {
    EXPECT_EQ(csvError("t_s,V\n0,3\n"),
              "wave.csv: the last time must be > 0 s (it is the waveform's duration), got 0.0");
}

TEST(WaveformCsv, LoadedWaveformInterpolatesAndEndsAtItsLastTime) {
    ScratchDir dir;
    const std::string path = dir.write("ramp-up.csv", "t_s,V\n0,0\n10,5\n12,5\n");
    Waveform w = sma::loadWaveform(path);
    EXPECT_EQ(w.type(), "csv");
    EXPECT_EQ(w.name(), "ramp-up");
    EXPECT_EQ(w.duration_s(), 12.0);
    EXPECT_DOUBLE_EQ(w.voltage(4), 2.0);
    EXPECT_EQ(w.voltage(12), 5.0);
    EXPECT_EQ(w.voltage(12.01), 0.0);
    EXPECT_EQ(w.vmax_V(), sma::kSupplyMax_V);
}

TEST(WaveformCsv, FileErrorsNameThePathAndLine) {
    ScratchDir dir;
    const std::string path = dir.write("bad.csv", "t_s,V\n0,0\n3,1\n2.5,2\n");
    try {
        sma::loadWaveform(path);
        FAIL();
    } catch (const WaveformError& e) {
        EXPECT_EQ(std::string(e.what()), path + ":4: time 2.5 is not after previous time 3.0");
    }
    try {
        sma::readWaveformCsv((dir.path / "missing.csv").string());
        FAIL();
    } catch (const WaveformError& e) {
        EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos) << e.what();
    }
}

TEST(WaveformCsv, JsonReferenceResolvesRelativeToTheJsonFolder) {
    ScratchDir dir;
    fs::create_directories(dir.path / "tables");
    dir.write("tables/steps.csv", "t_s,V\n0,1\n4,3\n");
    const std::string json = dir.write("steps.json", R"({"type": "csv", "file": "tables/steps.csv", "Vmax_V": 2})");
    Waveform w = sma::loadWaveform(json);
    EXPECT_EQ(w.duration_s(), 4.0);
    EXPECT_DOUBLE_EQ(w.voltage(1), 1.5);
    EXPECT_EQ(w.voltage(3), 2.0); // clamped to Vmax_V
    EXPECT_EQ(fs::path(w.file()), (dir.path / "tables/steps.csv").lexically_normal());

    // Round trip: toJson() names the resolved file, so it loads from anywhere.
    Waveform again = Waveform::fromJson(w.toJson());
    EXPECT_EQ(again.duration_s(), 4.0);
    EXPECT_DOUBLE_EQ(again.voltage(1), 1.5);
}

TEST(WaveformCsv, JsonReferenceToABadCsvNamesBothFiles) {
    ScratchDir dir;
    const std::string csv = dir.write("t.csv", "t_s,V\n0,0\n1,x\n");
    const std::string json = dir.write("t.json", R"({"type": "csv", "file": "t.csv"})");
    try {
        sma::loadWaveform(json);
        FAIL();
    } catch (const WaveformError& e) {
        EXPECT_EQ(std::string(e.what()), json + ": " + csv + ":3: voltage 'x' is not a finite number");
    }
}
