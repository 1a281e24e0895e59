// Recordings that no rig should produce - a time gap, R <= 0, no usable R, a sloppy metadata
// number, a params file that is gone - end in bounded time with a warning or an error that
// names the file and the key, never with minutes of sub-steps or a runaway reported as a result.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "estimators/estimator.h"
#include "estimators/offline_run.h"
#include "estimators/time_gap_guard.h"
#include "io/recording_params.h"
#include "io/recording_reader.h"
#include "model/material_params.h"
#include "model/sma_model.h"
#include "sim/plant_simulator.h"

namespace {

// 40 s of a 4 V pulse at 100 Hz with R from the wire's start value; `gapAt` rows later jump by `gap` s.
std::string recording(double gap, int gapAt, double R = 8.0, const std::string& meta = "", double pulse_V = 4.0) {
    std::string s = meta + "t_s,V_sma_V,R_meas_ohm\n";
    for (int k = 0; k < 4000; ++k) {
        const double t = k * 0.01 + (k >= gapAt ? gap : 0.0);
        const double V = (k % 1000) < 500 ? pulse_V : 0.0;
        s += std::to_string(t) + "," + std::to_string(V) + "," + (std::isnan(R) ? std::string("nan") : std::to_string(R)) + "\n";
    }
    return s;
}

} // namespace

TEST(TimeGap, EveryEstimatorCrossesA1e7SecondGapInBoundedTimeByRestarting) {
    // A wire at rest (0 V, its start resistance), so every filter agrees with the data and only
    // the gap is in question.
    const sma::SmaModel model(sma::loadParams("thesis-table-3.1"), sma::SystemKind::Spring);
    const double R0 = model.measuredResistance(model.initialState());
    const auto rec = sma::readRecordingFromString(recording(1e7, 2000, R0, "", 0.0), "gap.csv");
    const auto in = sma::est::estimationInput(rec);
    ASSERT_EQ(in.warnings.size(), 1u);
    EXPECT_NE(in.warnings[0].find("gap.csv: 1 time step(s) longer than 10 s"), std::string::npos) << in.warnings[0];
    const auto params = sma::loadParams("thesis-table-3.1");
    for (const auto& name : sma::est::estimatorNames()) {
        auto e = sma::est::makeEstimator(name, params, sma::SystemKind::Spring, {});
        const auto t0 = std::chrono::steady_clock::now();
        const auto m = sma::est::runEstimator(*e, in);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        EXPECT_LT(s, 10.0) << name;
        EXPECT_FALSE(m.diverged) << name;
        EXPECT_EQ(dynamic_cast<sma::est::TimeGapGuard&>(*e).gaps(), 1) << name;
        // After the restart the estimate is the wire's start again, not 1e7 s of model drift.
        const sma::est::Estimate& last = e->step({in.t.back() + 0.01, 0.0, R0});
        EXPECT_TRUE(std::isfinite(last.delta_mm) && std::abs(last.delta_mm) < 10.0) << name << ": " << last.delta_mm;
    }
}

TEST(TimeGap, ZeroStepsAreNoGapButAStepBackIs) {
    EXPECT_FALSE(sma::est::isTimeGap(1.0, 1.0));
    EXPECT_FALSE(sma::est::isTimeGap(1.0, 11.0));
    EXPECT_TRUE(sma::est::isTimeGap(1.0, 11.001));
    EXPECT_TRUE(sma::est::isTimeGap(1.0, 0.5));
    EXPECT_TRUE(sma::est::isTimeGap(1.0, NAN));
}

namespace {
// An estimator whose model runs away (what 1e7 s of openloop integration gave: 7e247 mm).
class Runaway : public sma::est::Estimator {
public:
    std::string name() const override { return "runaway"; }
    void reset() override {}
    const sma::est::Estimate& step(const sma::est::Sample& s) override {
        e_.t_s = s.t_s;
        e_.delta_mm = s.t_s > 1 ? 7e247 : 0.0;
        return e_;
    }
    sma::est::Estimate e_;
};
} // namespace

TEST(TimeGap, ARunawayEstimateIsFlaggedDivergedNotReportedAsAResult) {
    sma::est::TimeGapGuard g(std::make_unique<Runaway>());
    EXPECT_FALSE(g.step({0.0, 0, 8}).diverged);
    EXPECT_TRUE(g.step({2.0, 0, 8}).diverged);
}

TEST(TimeGap, ThePlantSimulatorRefusesAStepOfTooManySubStepsInsteadOfOverflowingAnInt) {
    sma::PlantSimulator sim(sma::SmaModel(sma::loadParams("thesis-table-3.1"), sma::SystemKind::Spring), 1e-3);
    try {
        sim.advance(1e7, 0.0, 0.0);
        FAIL() << "a 1e7 s step was integrated";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("sub-steps"), std::string::npos) << e.what();
    }
}

TEST(RecordingChecks, ResistancesAtOrBelowZeroAndNoUsableResistanceWarn) {
    const auto zero = sma::est::estimationInput(sma::readRecordingFromString(recording(0, 0, 0.0), "zero.csv"));
    ASSERT_EQ(zero.warnings.size(), 2u);
    EXPECT_NE(zero.warnings[0].find("zero.csv: 4000 row(s) have R_meas_ohm <= 0"), std::string::npos) << zero.warnings[0];
    EXPECT_NE(zero.warnings[1].find("no usable resistance measurement"), std::string::npos) << zero.warnings[1];
    const auto none = sma::est::estimationInput(sma::readRecordingFromString(recording(0, 0, NAN), "nan.csv"));
    ASSERT_EQ(none.warnings.size(), 1u);
    EXPECT_NE(none.warnings[0].find("nan.csv: no usable resistance"), std::string::npos) << none.warnings[0];
    const auto same =
        sma::est::estimationInput(sma::readRecordingFromString("t_s,V_sma_V,R_meas_ohm\n1,0,8\n1,0,8\n", "same.csv"));
    ASSERT_EQ(same.warnings.size(), 1u);
    EXPECT_NE(same.warnings[0].find("all 2 rows have the same time"), std::string::npos) << same.warnings[0];
    const auto fine = sma::est::estimationInput(sma::readRecordingFromString(recording(0, 0), "fine.csv"));
    EXPECT_TRUE(fine.warnings.empty());
}

TEST(RecordingChecks, MetadataNumbersAreParsedStrictlyNamingTheKey) {
    auto rec = [](const std::string& v) {
        return sma::readRecordingFromString("# noise_R_ohm: " + v + "\nt_s,V_sma_V,R_meas_ohm\n0,0,8\n", "n.csv");
    };
    EXPECT_DOUBLE_EQ(sma::measurementVarianceOfRecording(rec("0.05"), 1.0), 0.05 * 0.05);
    for (const char* bad : {"1,5", "abc", "0.05 ohm", "nan", "0", "-1", "1e300"}) {
        try {
            sma::measurementVarianceOfRecording(rec(bad), 1.0);
            ADD_FAILURE() << bad << " was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("n.csv: metadata 'noise_R_ohm'"), std::string::npos) << e.what();
        }
    }
    EXPECT_DOUBLE_EQ(sma::measurementVarianceOfRecording(
                         sma::readRecordingFromString("t_s,V_sma_V,R_meas_ohm\n0,0,8\n", "n.csv"), 2.0),
                     2.0); // absent: the fallback
}

TEST(RecordingChecks, AParamsFileThatCannotBeLoadedIsAnErrorUnlessParamsJsonIsPresent) {
    const auto gone = sma::readRecordingFromString("# params: /nonexistent/set.json\nt_s\n0\n", "g.csv");
    try {
        sma::paramsOfRecording(gone);
        FAIL() << "fell back to a builtin set";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("g.csv: metadata 'params'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("/nonexistent/set.json"), std::string::npos) << e.what();
    }
    const std::string json = sma::json::dump(sma::loadParams("thesis-table-3.1").toJson(), -1);
    const auto embedded =
        sma::readRecordingFromString("# params: /nonexistent/set.json\n# params_json: " + json + "\nt_s\n0\n", "e.csv");
    std::string label;
    EXPECT_NO_THROW(sma::paramsOfRecording(embedded, &label));
    EXPECT_EQ(label, "params_json of e.csv");
    const auto corrupt = sma::readRecordingFromString("# params_json: {\"a\": x}\nt_s\n0\n", "c.csv");
    try {
        sma::paramsOfRecording(corrupt);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("c.csv: metadata 'params_json'"), std::string::npos) << e.what();
    }
}
