// DSC transformation temperatures (6.2): overlap of the zones and the zone algorithm that applies.
#include <gtest/gtest.h>

#include "calibration/transformation_temperatures.h"

namespace sma::cal {
namespace {

TEST(CalibrationTemperatures, DscValuesOfSection62OverlapAtZeroStressAndNeedTheOverlappedAlgorithm) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const TemperatureCheck c = checkTransformationTemperatures(p, {46.75, 61.75, 57.58, 47.24, {}, {}});
    EXPECT_TRUE(c.overlapsAtZeroStress);
    ASSERT_TRUE(c.overlapRange_MPa.has_value());
    EXPECT_EQ(c.overlapRange_MPa->first, 0.0);
    EXPECT_EQ(c.algorithm, ZoneAlgorithm::Overlapped);
    EXPECT_EQ(toJson(c).find("zone_algorithm")->asString(), "overlapped");
    EXPECT_TRUE(toJson(c).find("overlaps_at_zero_stress")->asBool());
}

TEST(CalibrationTemperatures, Table31ValuesAreSeparateAtZeroStressButCrossAt120MPa) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const TemperatureCheck c = checkTransformationTemperatures(p, {60, 75, 58, 45, {}, {}});
    EXPECT_FALSE(c.overlapsAtZeroStress);
    ASSERT_TRUE(c.overlapRange_MPa.has_value());
    // Ms + s/CM = As + s/CA with CM 10, CA 12: s = (60 - 58) / (1/10 - 1/12) = 120 MPa.
    EXPECT_NEAR(c.overlapRange_MPa->first, 120.0, 0.5);
    EXPECT_EQ(c.algorithm, ZoneAlgorithm::Overlapped);
}

TEST(CalibrationTemperatures, EqualSlopesKeepSeparatedZonesSeparated) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const TemperatureCheck c = checkTransformationTemperatures(p, {60, 75, 58, 45, 10.0, 10.0});
    EXPECT_FALSE(c.overlapsAtZeroStress);
    EXPECT_FALSE(c.overlapRange_MPa.has_value());
    EXPECT_EQ(c.algorithm, ZoneAlgorithm::Separated);
    EXPECT_TRUE(toJson(c).find("overlap_stress_range_MPa")->isNull());
}

TEST(CalibrationTemperatures, BadOrderingIsRejectedNamingTheFields) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    try {
        checkTransformationTemperatures(p, {60, 75, 45, 58, {}, {}});
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("Mf_C"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("Ms_C"), std::string::npos) << e.what();
    }
    EXPECT_THROW(checkTransformationTemperatures(p, {75, 60, 58, 45, {}, {}}), std::invalid_argument);
    EXPECT_THROW(checkTransformationTemperatures(p, {60, 75, 58, 45, -1.0, {}}), std::invalid_argument);
}

TEST(CalibrationTemperatures, ApplyWritesTheTemperaturesAndRecordsThePreviousOnes) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const MaterialParams out =
        applyTransformationTemperatures(p, {46.75, 61.75, 57.58, 47.24, 15.0, {}}, "DSC 5 C/min");
    EXPECT_EQ(out.material.As, 46.75);
    EXPECT_EQ(out.material.Mf, 47.24);
    EXPECT_EQ(out.material.CA, 15.0);
    EXPECT_EQ(out.material.CM, 10.0);
    const json::Value& e = out.extra.find("calibration")->asArray().back();
    EXPECT_EQ(e.find("what")->asString(), "transformation-temperatures");
    EXPECT_EQ(e.find("from")->asString(), "DSC 5 C/min");
    EXPECT_EQ(e.find("result")->find("previous")->find("As_C")->asNumber(), 60.0);
}

TEST(CalibrationTemperatures, AStatedUncertaintyBecomesTheEstimatorsTemperaturePrior) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    TransformationTemperatures t{46.75, 61.75, 57.58, 47.24, {}, {}};
    EXPECT_EQ(applyTransformationTemperatures(p, t, "DSC").uncertainty.transformation_T_sd_C,
              p.uncertainty.transformation_T_sd_C);  // none given: the set's stays
    t.sd_C = 1.0;
    const MaterialParams out = applyTransformationTemperatures(p, t, "DSC");
    EXPECT_EQ(out.uncertainty.transformation_T_sd_C, 1.0);
    const json::Value& r = *out.extra.find("calibration")->asArray().back().find("result");
    EXPECT_EQ(r.find("sd_C")->asNumber(), 1.0);
    EXPECT_EQ(r.find("previous")->find("transformation_T_sd_C")->asNumber(), 3.5);
    t.sd_C = 0.0;
    try {
        checkTransformationTemperatures(p, t);
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("sd_C (0)"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace sma::cal
