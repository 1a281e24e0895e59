// Young's modulus of the beam sheet from a tensile test and its flexural rigidity (4.4.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "calibration/beam_modulus_fit.h"
#include "io/recording_reader.h"
#include "sim/gaussian_noise.h"

namespace sma::cal {
namespace {

const std::string kData = std::string(SMA_TEST_DATA_DIR) + "/calibration/";

// A tensile record: toe (seating) to 0.2 %, linear E to 2 %, then yielding to a peak at 5 %.
TensileData syntheticTest(double E, double noiseSd, std::uint64_t seed) {
    GaussianNoise noise(seed);
    TensileData d;
    d.source = "tensile";
    for (int i = 0; i <= 300; ++i) {
        const double e = 0.0002 * i;
        double s = e < 0.002 ? E * e * e / 0.004 : E * (e - 0.001);
        if (e > 0.02) s -= E / 0.06 * (e - 0.02) * (e - 0.02);
        d.strain.push_back(e);
        d.stress_MPa.push_back(s + (i ? noise(noiseSd) : 0.0));
    }
    return d;
}

TEST(CalibrationBeamModulus, DetectsTheLinearRangeBetweenToeAndYieldAndRecoversE) {
    const TensileData d = syntheticTest(1209.0, 0.05, 11);
    const BeamModulusFit f = fitBeamModulus(d, thesisBeamGeometry());
    EXPECT_TRUE(f.detected);
    EXPECT_NEAR(f.E_MPa / 1209.0, 1.0, 0.005);
    EXPECT_LT(f.E_ci95_low, f.E_MPa);
    EXPECT_GT(f.E_ci95_high, f.E_MPa);
    EXPECT_GE(f.strainLow, 0.0012) << "the toe is not linear";
    EXPECT_LE(f.strainLow, 0.004);
    EXPECT_GE(f.strainHigh, 0.015);
    EXPECT_LE(f.strainHigh, 0.026) << "the yielding part is not linear";
    std::cout << "[ measured ] E " << f.E_MPa << " MPa over strain " << f.strainLow << ".." << f.strainHigh
              << " (" << f.n << " points), EI " << f.EI_Nmm2 << " N mm^2\n";
}

TEST(CalibrationBeamModulus, RigidityIsEbhCubedOverTwelveForTheParameterSetsBeam) {
    const BeamModulusFit f = fitBeamModulus(syntheticTest(1209.0, 0.0, 1), thesisBeamGeometry());
    EXPECT_NEAR(f.E_MPa, 1209.0, 1209.0 * 2.5e-4);  // measured error 0.14 MPa (1.2e-4)
    // Table 3.3: 1209 MPa x 10 mm x (1.4 mm)^3 / 12 = 2764.58 N mm^2.
    EXPECT_NEAR(f.EI_Nmm2, 2764.58, 2764.58 * 2.5e-4);  // measured 1.2e-4 relative
    EXPECT_NEAR(f.EI_Nmm2, f.E_MPa * 10.0 * 1.4 * 1.4 * 1.4 / 12.0, 1e-9);
}

TEST(CalibrationBeamModulus, GivenRangeIsUsedAsIs) {
    BeamModulusOptions o;
    o.strainRange = std::pair{0.004, 0.012};
    const BeamModulusFit f = fitBeamModulus(syntheticTest(1209.0, 0.0, 1), thesisBeamGeometry(), o);
    EXPECT_FALSE(f.detected);
    EXPECT_NEAR(f.strainLow, 0.004, 1e-12);
    EXPECT_NEAR(f.strainHigh, 0.012, 1e-12);
    EXPECT_EQ(f.n, 41u);
    EXPECT_NEAR(f.E_MPa, 1209.0, 1e-6);
}

TEST(CalibrationBeamModulus, ReadsTheFixtureAndIgnoresTheFracturePoint) {
    const Recording rec = readRecording(kData + "acrylic-tensile.csv");
    const BeamModulusFit f = fitBeamModulus(tensileDataFromRecording(rec), thesisBeamGeometry());
    EXPECT_NEAR(f.E_MPa / 1209.0, 1.0, 0.004);  // measured 0.9982
    const json::Value j = toJson(f);
    EXPECT_TRUE(j.find("E_MPa")->isNumber());
    EXPECT_TRUE(j.find("EI_Nmm2")->isNumber());
}

TEST(CalibrationBeamModulus, StrainInPercentIsConverted) {
    const Recording rec = readRecordingFromString("strain_pct,stress_MPa\n0,0\n0.1,1.2\n0.2,2.4\n0.3,3.6\n", "pct.csv");
    const TensileData d = tensileDataFromRecording(rec);
    EXPECT_TRUE(d.percentInFile);
    EXPECT_NEAR(d.strain[1], 0.001, 1e-15);
    BeamModulusOptions o;
    o.strainRange = std::pair{0.0, 0.003};
    EXPECT_NEAR(fitBeamModulus(d, thesisBeamGeometry(), o).E_MPa, 1200.0, 1e-9);
}

TEST(CalibrationBeamModulus, BadInputNamesTheFileAndWhatIsWrong) {
    auto message = [](const std::string& csv, const BeamModulusOptions& o = {}) -> std::string {
        try {
            fitBeamModulus(tensileDataFromRecording(readRecordingFromString(csv, "t.csv")), thesisBeamGeometry(), o);
        } catch (const std::exception& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(message("strain,stress_MPa\n0,1\n0.1,1\n0.2,1\n").find("t.csv: column stress_MPa is constant"),
              std::string::npos);
    EXPECT_NE(message("strain,stress_MPa\n0,0\n0.1,1\n").find("at least 3"), std::string::npos);
    EXPECT_NE(message("strain,force_N\n0,0\n0.1,1\n0.2,2\n").find("stress_MPa"), std::string::npos);
    BeamModulusOptions o;
    o.strainRange = std::pair{0.5, 0.6};
    EXPECT_NE(message("strain,stress_MPa\n0,0\n0.1,1\n0.2,2\n", o).find("holds 0 points"), std::string::npos);
    BeamGeometry noSection = thesisBeamGeometry();
    noSection.width_mm = 0;
    EXPECT_THROW(fitBeamModulus(syntheticTest(1209.0, 0.0, 1), noSection), std::invalid_argument);
}

TEST(CalibrationBeamModulus, ApplyReplacesEAndEI) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    BeamModulusOptions o;
    o.strainRange = std::pair{0.004, 0.012};
    const BeamModulusFit f = fitBeamModulus(syntheticTest(1300.0, 0.0, 1), p.beam.geometry, o);
    const MaterialParams out = applyBeamModulus(p, f, "tensile.csv");
    EXPECT_NEAR(out.beam.geometry.E_MPa, 1300.0, 1e-6);
    EXPECT_NEAR(out.beam.geometry.EI_Nmm2, 1300.0 * 10.0 * 1.4 * 1.4 * 1.4 / 12.0, 1e-6);
    EXPECT_EQ(out.extra.find("calibration")->asArray().back().find("what")->asString(), "beam-modulus");
    // EI scales with E, so the modulus interval is the bias stiffness prior of selfsense.
    const double sd = std::max(std::log(f.E_MPa / f.E_ci95_low), std::log(f.E_ci95_high / f.E_MPa)) / 1.96;
    EXPECT_NEAR(out.uncertainty.stiffness_rel_sd, std::max(0.002, sd), 1e-12);
}

} // namespace
} // namespace sma::cal
