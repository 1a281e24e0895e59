// Measurement noise of the resistance channel with a known resistor in place of the wire (4.3.3a).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include "calibration/noise_calibration.h"
#include "io/recording_reader.h"
#include "sim/gaussian_noise.h"

namespace sma::cal {
namespace {

TEST(CalibrationNoise, RecoversTheInjectedVarianceWithinFivePercentFrom6000Samples) {
    const double nominal = 20.0, bias = 0.03, sd = 0.05;  // R1 = 20 ohm of 4.3.3
    GaussianNoise noise(99);
    NoiseData d;
    d.source = "resistor.csv";
    d.channel = "R_meas_ohm";
    for (int i = 0; i < 6000; ++i) d.R_ohm.push_back(nominal + bias + noise(sd));
    const NoiseCalibration c = calibrateNoise(d, nominal);
    EXPECT_EQ(c.n, 6000u);
    EXPECT_NEAR(c.variance_ohm2 / (sd * sd), 1.0, 0.05);
    EXPECT_NEAR(c.bias_ohm, bias, 3.0 * c.bias_se_ohm);
    EXPECT_EQ(c.r_ohm2, c.variance_ohm2);
    std::size_t total = 0;
    for (auto k : c.histogram.counts) total += k;
    EXPECT_EQ(total, 6000u);
    EXPECT_EQ(c.histogram.counts.size(), 20u);
    std::cout << "[ measured ] variance " << c.variance_ohm2 << " ohm^2 (injected " << sd * sd << "), bias "
              << c.bias_ohm << " ohm (injected " << bias << ")\n";
}

TEST(CalibrationNoise, ComputesTheResistanceFromTheDividerVoltagesWithEq42) {
    // 0.1 V across R1 = 20 ohm and R0 = 5 ohm (4.3.3a): V_sma = 0.08 V.
    std::ostringstream csv;
    csv << "t_s,V_T_V,V_sma_V\n";
    GaussianNoise noise(5);
    for (int i = 0; i < 500; ++i) csv << 0.01 * i << "," << 0.1 << "," << 0.08 + noise(2e-5) << "\n";
    const NoiseData d = noiseDataFromRecording(readRecordingFromString(csv.str(), "divider.csv"));
    EXPECT_NE(d.channel.find("V_T_V/V_sma_V"), std::string::npos);
    ASSERT_EQ(d.R_ohm.size(), 500u);
    const NoiseCalibration c = calibrateNoise(d, 20.0);
    EXPECT_NEAR(c.mean_ohm, 20.0, 0.003);  // measured error 0.0012
    // dR/dV_sma = R0 V_T / (V_T - V_sma)^2 = 1250 ohm/V: sd 2e-5 V -> 0.025 ohm.
    EXPECT_NEAR(c.sd_ohm, 0.025, 0.025 * 0.006);  // measured 0.3 %
}

TEST(CalibrationNoise, PrefersTheResistanceColumnAndSkipsEmptyCells) {
    const Recording rec = readRecordingFromString(
        "t_s,V_T_V,V_sma_V,R_meas_ohm\n0,0.1,0.08,20.1\n0.01,0.1,0.08,\n0.02,0.1,0.08,19.9\n", "r.csv");
    const NoiseData d = noiseDataFromRecording(rec);
    EXPECT_EQ(d.channel, "R_meas_ohm");
    EXPECT_EQ(d.R_ohm.size(), 2u);
    EXPECT_EQ(d.skipped, 1u);
    const NoiseData v = noiseDataFromRecording(rec, NoiseChannel::Voltages);
    EXPECT_EQ(v.R_ohm.size(), 3u);
    EXPECT_NEAR(v.R_ohm[0], 20.0, 1e-9);
}

TEST(CalibrationNoise, BadInputNamesTheFileAndWhatIsWrong) {
    auto message = [](const std::function<void()>& f) -> std::string {
        try {
            f();
        } catch (const std::exception& e) {
            return e.what();
        }
        return "";
    };
    NoiseData flat{std::vector<double>(50, 20.0), "flat.csv", "R_meas_ohm", 0, {}};
    const std::string m1 = message([&] { calibrateNoise(flat, 20.0); });
    EXPECT_NE(m1.find("flat.csv"), std::string::npos) << m1;
    EXPECT_NE(m1.find("constant"), std::string::npos) << m1;
    NoiseData few{{20.0, 20.1, 19.9}, "few.csv", "R_meas_ohm", 0, {}};
    EXPECT_NE(message([&] { calibrateNoise(few, 20.0); }).find("at least 10"), std::string::npos);
    EXPECT_THROW(calibrateNoise(NoiseData{std::vector<double>(20, 1.0), "x", "R", 0, {}}, 0.0), std::invalid_argument);
    const std::string m2 = message([] {
        noiseDataFromRecording(readRecordingFromString("V_T_V,V_sma_V\n0.1,0.08\n0.05,0.08\n", "bad.csv"));
    });
    EXPECT_NE(m2.find("bad.csv: data row 2"), std::string::npos) << m2;
    const std::string m3 = message([] { noiseDataFromRecording(readRecordingFromString("t_s,x\n0,1\n", "none.csv")); });
    EXPECT_NE(m3.find("none.csv"), std::string::npos) << m3;
    EXPECT_NE(m3.find("V_T_V"), std::string::npos) << m3;
}

} // namespace
} // namespace sma::cal
