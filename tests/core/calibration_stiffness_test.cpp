// Spring stiffness from force-displacement pairs (4.3.2) and the statistics behind it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "calibration/linear_fit.h"
#include "calibration/stiffness_fit.h"
#include "calibration/student_t.h"
#include "io/recording_reader.h"
#include "sim/gaussian_noise.h"

namespace sma::cal {
namespace {

const std::string kData = std::string(SMA_TEST_DATA_DIR) + "/calibration/";

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(CalibrationStudentT, QuantilesMatchTheTables) {
    EXPECT_NEAR(studentTQuantile(0.975, 1), 12.7062047, 1e-6);
    EXPECT_NEAR(studentTQuantile(0.975, 2), 4.30265273, 1e-7);
    EXPECT_NEAR(studentTQuantile(0.975, 6), 2.44691185, 1e-7);
    EXPECT_NEAR(studentTQuantile(0.975, 30), 2.04227246, 1e-7);
    EXPECT_NEAR(studentTQuantile(0.995, 10), 3.16927267, 1e-7);
    EXPECT_NEAR(studentTQuantile(0.975, 1e6), 1.95996, 1e-4);  // the normal limit
    EXPECT_NEAR(studentTQuantile(0.025, 6), -studentTQuantile(0.975, 6), 1e-12);
    EXPECT_EQ(studentTQuantile(0.5, 4), 0.0);
    EXPECT_NEAR(studentTCdf(1.0, 1), 0.75, 1e-12);  // t with 1 dof is Cauchy
    EXPECT_NEAR(studentTQuantile(0.95, 4), 2.13184679, 1e-8);
    EXPECT_NEAR(studentTQuantile(0.999, 7), 4.78528963, 1e-8);
    EXPECT_NEAR(studentTCdf(2.0, 5), 0.949030260585, 1e-11);
    EXPECT_NEAR(studentTCdf(-1.5, 3), 0.115291932622, 1e-11);
    EXPECT_TRUE(std::isnan(studentTCdf(NAN, 3)));
    EXPECT_THROW(studentTQuantile(1.0, 3), std::invalid_argument);
    EXPECT_THROW(studentTQuantile(0.9, 0), std::invalid_argument);
}

TEST(CalibrationLinearFit, ExactLineHasZeroResidualsAndUnitR2) {
    const LinearFit f = fitLine({1, 2, 3, 4}, {3, 5, 7, 9});
    EXPECT_NEAR(f.slope, 2.0, 1e-12);
    EXPECT_NEAR(f.intercept, 1.0, 1e-12);
    EXPECT_NEAR(f.r2, 1.0, 1e-12);
    for (double r : f.residuals) EXPECT_NEAR(r, 0.0, 1e-12);
}

TEST(CalibrationLinearFit, StandardErrorOfTheSlopeFollowsTheTextbookFormula) {
    // x = 1..5, y with residuals e: se = sqrt(SSE / (n - 2) / Sxx), Sxx = 10.
    const LinearFit f = fitLine({1, 2, 3, 4, 5}, {2.1, 3.9, 6.2, 7.8, 10.1});
    double sse = 0;
    for (double r : f.residuals) sse += r * r;
    EXPECT_NEAR(f.slopeSe, std::sqrt(sse / 3.0 / 10.0), 1e-12);
    const auto [lo, hi] = f.slopeInterval(0.95);
    EXPECT_NEAR(hi - f.slope, studentTQuantile(0.975, 3) * f.slopeSe, 1e-12);
    EXPECT_NEAR(f.slope - lo, hi - f.slope, 1e-12);
}

TEST(CalibrationStiffness, RecoversKsWithinOnePercentFromEightNoisyMassesAndTheIntervalHoldsIt) {
    const double Ks = 0.24;  // N/mm, thesis 4.3.2
    GaussianNoise noise(2024);
    StiffnessData d;
    d.source = "masses";
    for (int m = 10; m <= 80; m += 10) {
        const double F = m * 1e-3 * kStandardGravity_m_per_s2;
        d.force_N.push_back(F);
        d.delta_mm.push_back(F / Ks + noise(0.01));  // laser sd 0.01 mm
    }
    const StiffnessFit f = fitStiffness(d);
    EXPECT_EQ(f.n, 8u);
    EXPECT_NEAR(f.Ks_N_per_mm / Ks, 1.0, 0.0065);  // measured 0.9969
    EXPECT_LE(f.Ks_ci95_low, Ks);
    EXPECT_GE(f.Ks_ci95_high, Ks);
    EXPECT_LT(f.Ks_ci95_low, f.Ks_N_per_mm);
    EXPECT_GT(f.Ks_ci95_high, f.Ks_N_per_mm);
    EXPECT_GT(f.r2, 0.999);
    EXPECT_EQ(f.residuals_mm.size(), 8u);
    std::cout << "[ measured ] Ks " << f.Ks_N_per_mm << " N/mm, 95 % CI [" << f.Ks_ci95_low << ", "
              << f.Ks_ci95_high << "], r2 " << f.r2 << "\n";
}

TEST(CalibrationStiffness, ReadsMassesInGramsAndConvertsWithStandardGravity) {
    const StiffnessData d = stiffnessDataFromRecording(readRecording(kData + "spring-masses.csv"));
    EXPECT_EQ(d.forceColumn, "mass_g");
    ASSERT_EQ(d.force_N.size(), 8u);
    EXPECT_NEAR(d.force_N[0], 0.010 * 9.80665, 1e-12);
    const StiffnessFit f = fitStiffness(d);
    EXPECT_NEAR(f.Ks_N_per_mm, 0.24, 3e-4);  // measured error 1.5e-4
    const json::Value j = toJson(f);
    EXPECT_TRUE(j.find("Ks_N_per_mm")->isNumber());
    EXPECT_EQ(j.find("Ks_ci95_N_per_mm")->size(), 2u);
    EXPECT_TRUE(j.find("r2")->isNumber());
    EXPECT_EQ(j.find("residuals_mm")->size(), 8u);
}

TEST(CalibrationStiffness, ReadsForcesInNewtonsAndFitsAnExactSpring) {
    const StiffnessFit f = fitStiffness(stiffnessDataFromRecording(readRecording(kData + "spring-forces.csv")));
    EXPECT_NEAR(f.Ks_N_per_mm, 0.24, 5e-6);  // measured error 2.2e-6
    EXPECT_NEAR(f.intercept_N, 0.0, 1e-5);  // measured -3.2e-6
}

TEST(CalibrationStiffness, BadInputNamesTheFileAndWhatIsWrong) {
    auto fit = [](const std::string& file) {
        return errorOf([&] { fitStiffness(stiffnessDataFromRecording(readRecording(kData + file))); });
    };
    const std::string constant = fit("spring-constant-mass.csv");
    EXPECT_NE(constant.find("spring-constant-mass.csv"), std::string::npos) << constant;
    EXPECT_NE(constant.find("mass_g is constant"), std::string::npos) << constant;
    const std::string two = fit("spring-two-points.csv");
    EXPECT_NE(two.find("spring-two-points.csv"), std::string::npos) << two;
    EXPECT_NE(two.find("at least 3"), std::string::npos) << two;
    const std::string noDelta = fit("spring-no-delta.csv");
    EXPECT_NE(noDelta.find("spring-no-delta.csv"), std::string::npos) << noDelta;
    EXPECT_NE(noDelta.find("delta_mm"), std::string::npos) << noDelta;
    const std::string noLoad =
        errorOf([] { stiffnessDataFromRecording(readRecordingFromString("x,delta_mm\n1,2\n", "pairs.csv")); });
    EXPECT_NE(noLoad.find("mass_g or force_N"), std::string::npos) << noLoad;
    const std::string empty = errorOf(
        [] { stiffnessDataFromRecording(readRecordingFromString("force_N,delta_mm\n1,2\n2,\n3,6\n", "pairs.csv")); });
    EXPECT_NE(empty.find("pairs.csv: column delta_mm, data row 2"), std::string::npos) << empty;
}

TEST(CalibrationStiffness, ApplyReplacesKsAndRecordsTheFit) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    StiffnessData d{{0.1, 0.2, 0.3}, {0.5, 1.0, 1.5}, "pairs.csv", "force_N"};
    const MaterialParams out = applyStiffness(p, fitStiffness(d), "pairs.csv");
    EXPECT_NEAR(out.spring.Ks_N_per_mm, 0.2, 1e-12);
    const json::Value& e = out.extra.find("calibration")->asArray().back();
    EXPECT_EQ(e.find("what")->asString(), "stiffness");
    EXPECT_EQ(e.find("result")->find("previous_Ks_N_per_mm")->asNumber(), 0.24);
}

TEST(CalibrationStiffness, ApplyHandsTheIntervalToTheEstimatorsStiffnessPrior) {
    // Eight masses with 0.01 mm laser noise: the interval is a fraction of a percent wide, and
    // the set then tells selfsense how well its Ks is known.
    const MaterialParams p = loadParams("thesis-table-3.1");
    StiffnessData d{{}, {}, "pairs.csv", "force_N"};
    const double noise[] = {0.01, -0.008, 0.004, -0.012, 0.009, -0.003, 0.006, -0.007};
    for (int k = 0; k < 8; ++k) {
        d.force_N.push_back(0.1 * (k + 1));
        d.delta_mm.push_back(d.force_N.back() / 0.25 + noise[k]);
    }
    const StiffnessFit f = fitStiffness(d);
    const MaterialParams out = applyStiffness(p, f, "pairs.csv");
    const double expected = std::max(std::log(f.Ks_N_per_mm / f.Ks_ci95_low), std::log(f.Ks_ci95_high / f.Ks_N_per_mm)) / 1.96;
    EXPECT_NEAR(out.uncertainty.stiffness_rel_sd, std::max(0.002, expected), 1e-12);
    EXPECT_LT(out.uncertainty.stiffness_rel_sd, 0.01);  // measured 0.0044
    EXPECT_EQ(out.extra.find("calibration")->asArray().back().find("result")->find("previous_stiffness_rel_sd")->asNumber(),
              p.uncertainty.stiffness_rel_sd);
    // An exact spring is still not known better than 0.2 %: the rig around it is not exact.
    StiffnessData exact{{0.1, 0.2, 0.3}, {0.5, 1.0, 1.5}, "pairs.csv", "force_N"};
    EXPECT_EQ(applyStiffness(p, fitStiffness(exact), "pairs.csv").uncertainty.stiffness_rel_sd, 0.002);
}

} // namespace
} // namespace sma::cal
