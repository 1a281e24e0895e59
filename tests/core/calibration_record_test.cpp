// A calibration writes a new parameter file with the fit recorded in it, never over the old one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "calibration/calibration_record.h"
#include "io/recording_format.h"

namespace sma::cal {
namespace {

namespace fs = std::filesystem;

struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("sma_calibration_record_" + std::to_string(::getpid()));
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
};

TEST(CalibrationRecord, AppendsEntriesWithWhatWhenFromAndResult) {
    MaterialParams p = loadParams("thesis-table-3.1");
    json::Value r1;
    r1.set("Ks_N_per_mm", 0.25);
    const auto when = std::chrono::system_clock::time_point{} + std::chrono::hours(24 * 365 * 54);
    appendCalibrationRecord(p, "stiffness", "pairs.csv", r1, when);
    appendCalibrationRecord(p, "heat", "rec.csv", json::Value(json::Object{}));
    const json::Value* list = p.extra.find("calibration");
    ASSERT_TRUE(list && list->isArray());
    ASSERT_EQ(list->size(), 2u);
    const json::Value& first = list->asArray()[0];
    EXPECT_EQ(first.find("what")->asString(), "stiffness");
    EXPECT_EQ(first.find("from")->asString(), "pairs.csv");
    EXPECT_EQ(first.find("when")->asString(), formatUtcTimestamp(when));
    EXPECT_EQ(first.find("when")->asString().back(), 'Z');
    EXPECT_EQ(first.find("result")->find("Ks_N_per_mm")->asNumber(), 0.25);
    EXPECT_EQ(list->asArray()[1].find("what")->asString(), "heat");
    EXPECT_TRUE(p.extra.find("sources") != nullptr) << "other extra keys are kept";
}

TEST(CalibrationRecord, WritesANewFileThatLoadsBackWithItsHistory) {
    TempDir dir;
    MaterialParams p = loadParams("thesis-table-3.1");
    appendCalibrationRecord(p, "stiffness", "pairs.csv", json::Value(json::Object{}));
    p.name = paramsNameForFile((dir.path / "fitted.json").string());
    EXPECT_EQ(p.name, "fitted");
    const std::string out = (dir.path / "fitted.json").string();
    writeCalibratedParams(p, out, "thesis-table-3.1");
    const MaterialParams back = loadParams(out);
    EXPECT_EQ(back.name, "fitted");
    EXPECT_EQ(back.extra.find("calibration")->size(), 1u);
}

TEST(CalibrationRecord, RefusesToOverwriteTheInputOrAnExistingFile) {
    TempDir dir;
    const MaterialParams p = loadParams("thesis-table-3.1");
    const std::string in = (dir.path / "set.json").string();
    json::writeFile(in, p.toJson());
    try {
        writeCalibratedParams(p, in, in, true);
        FAIL() << "overwrote the input";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("input parameter file"), std::string::npos) << e.what();
    }
    // The same file by another spelling is still the input.
    EXPECT_THROW(writeCalibratedParams(p, (dir.path / "." / "set.json").string(), in, true), std::invalid_argument);
    const std::string other = (dir.path / "other.json").string();
    std::ofstream(other) << "{}";
    EXPECT_THROW(writeCalibratedParams(p, other, in), std::invalid_argument);
    EXPECT_NO_THROW(writeCalibratedParams(p, other, in, true));
    // A set that does not validate is not written.
    MaterialParams bad = p;
    bad.material.Mf = 70;
    EXPECT_THROW(writeCalibratedParams(bad, (dir.path / "bad.json").string(), in), std::invalid_argument);
    EXPECT_FALSE(fs::exists(dir.path / "bad.json"));
}

} // namespace
} // namespace sma::cal
