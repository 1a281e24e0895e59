// The noise calibration's check that its recording is a constant resistance
// (calibration/constant_resistance_check.h): white noise passes, a heated wire, a drifting or
// wandering resistance and a changing voltage do not.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "calibration/constant_resistance_check.h"
#include "calibration/noise_calibration.h"

using namespace sma;

namespace {
// A recording of n samples of R = 20 + f(k) + noise, with V_cmd_V = v(k).
template <class F, class V>
Recording record(std::size_t n, F f, V v, unsigned seed = 3) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, 0.05);
    Recording rec;
    rec.source = "res.csv";
    rec.columns = {"t_s", "V_cmd_V", "R_meas_ohm"};
    rec.data.assign(3, {});
    for (std::size_t k = 0; k < n; ++k) {
        rec.data[0].push_back(0.01 * k);
        rec.data[1].push_back(v(k));
        rec.data[2].push_back(20 + f(k) + noise(rng));
    }
    return rec;
}
std::vector<std::string> check(const Recording& rec) { return cal::noiseDataFromRecording(rec).warnings; }
} // namespace

TEST(ConstantResistanceCheck, AResistorAtConstantVoltagePasses) {
    for (unsigned seed = 1; seed <= 20; ++seed)
        EXPECT_TRUE(check(record(2000, [](std::size_t) { return 0.0; }, [](std::size_t) { return 1.0; }, seed)).empty())
            << "seed " << seed;
}

TEST(ConstantResistanceCheck, AChangingVoltageIsNamed) {
    const auto w = check(record(2000, [](std::size_t) { return 0.0; }, [](std::size_t k) { return k < 1000 ? 0.0 : 6.2; }));
    ASSERT_FALSE(w.empty());
    EXPECT_NE(w[0].find("V_cmd_V 0 .. 6.2 V"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("record a known resistor"), std::string::npos) << w[0];
    EXPECT_EQ(w[0].rfind("res.csv: ", 0), 0u) << w[0];
}

TEST(ConstantResistanceCheck, ADriftOfTwiceTheNoiseIsNamed) {
    const auto w = check(record(2000, [](std::size_t k) { return 0.1 * double(k) / 2000; }, [](std::size_t) { return 1.0; }));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("R drifts by 0.1"), std::string::npos) << w[0];
}

TEST(ConstantResistanceCheck, AWanderingResistanceIsNamed) {
    // Heating cycles: R up and down, no net drift (three whole cycles of a cosine).
    const auto w = check(record(3000, [](std::size_t k) { return 0.5 * std::cos(6 * M_PI * double(k) / 2999); },
                               [](std::size_t) { return 1.0; }));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("R wanders"), std::string::npos) << w[0];
}

TEST(ConstantResistanceCheck, TheCalibrationCarriesTheWarnings) {
    const Recording rec = record(2000, [](std::size_t) { return 0.0; }, [](std::size_t k) { return k < 1000 ? 1.0 : 2.0; });
    const cal::NoiseCalibration c = cal::calibrateNoise(cal::noiseDataFromRecording(rec), 20);
    ASSERT_EQ(c.warnings.size(), 1u);
    const json::Value j = cal::toJson(c);
    ASSERT_TRUE(j.find("warnings") && j.find("warnings")->isArray());
    EXPECT_EQ(j.find("warnings")->asArray().size(), 1u);
}
