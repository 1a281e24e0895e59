// Rig files: the shipped ones load, defaults are the thesis rig, and every bad
// value is refused with the file and the field named.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "devices/rig/rig_config.h"

using namespace sma::dev;

namespace {
std::string expectError(const std::string& json) {
    try {
        parseRigConfig(sma::json::parse(json), "bad.json");
    } catch (const RigConfigError& e) {
        return e.what();
    }
    ADD_FAILURE() << "accepted: " << json;
    return {};
}
} // namespace

TEST(RigConfig, EveryShippedRigFileLoads) {
    int n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(SMA_RIG_DIR)) {
        if (entry.path().extension() != ".json") continue;
        EXPECT_NO_THROW(loadRigConfig(entry.path().string())) << entry.path();
        ++n;
    }
    EXPECT_GE(n, 3);
}

TEST(RigConfig, DefaultsAreTheThesisRig) {
    const RigConfig c = defaultSimulatedRig();
    EXPECT_EQ(c.daqKind, RigConfig::DaqKind::Simulated);
    EXPECT_EQ(c.drive, DriveMode::Analog);
    EXPECT_DOUBLE_EQ(c.conditioning.R0_ohm, 5.0);             // 4.2
    EXPECT_DOUBLE_EQ(c.conditioning.laserGain_mm_per_V, 25.0); // 4.1
    EXPECT_DOUBLE_EQ(c.conditioning.dividerVT, 2.0);           // 7.4
    EXPECT_DOUBLE_EQ(c.analog.gain, 4.0);                      // 4.2 / 7.2
    EXPECT_DOUBLE_EQ(c.rateHz, 100.0);
}

// The shipped simulated.json is what `--rig simulated` and the GUI's simulated rig run, so a user
// who copies it to edit starts from the same rig (limits, interlock, noise, chain).
TEST(RigConfig, TheShippedSimulatedFileIsTheBuiltInSimulatedRig) {
    const RigConfig f = loadRigConfig(std::string(SMA_RIG_DIR) + "/simulated.json");
    const RigConfig d = defaultSimulatedRig();
    EXPECT_EQ(f.daqKind, d.daqKind);
    EXPECT_EQ(f.drive, d.drive);
    EXPECT_DOUBLE_EQ(f.rateHz, d.rateHz);
    EXPECT_DOUBLE_EQ(f.senseVoltage_V, d.senseVoltage_V);
    EXPECT_DOUBLE_EQ(f.analog.gain, d.analog.gain);
    EXPECT_DOUBLE_EQ(f.analog.fullScale_V, d.analog.fullScale_V);
    EXPECT_DOUBLE_EQ(f.conditioning.R0_ohm, d.conditioning.R0_ohm);
    EXPECT_DOUBLE_EQ(f.conditioning.adcReference_V, d.conditioning.adcReference_V);
    EXPECT_DOUBLE_EQ(f.conditioning.adcFullScale_counts, d.conditioning.adcFullScale_counts);
    EXPECT_DOUBLE_EQ(f.conditioning.dividerVT, d.conditioning.dividerVT);
    EXPECT_DOUBLE_EQ(f.conditioning.dividerVsma, d.conditioning.dividerVsma);
    EXPECT_DOUBLE_EQ(f.conditioning.laserGain_mm_per_V, d.conditioning.laserGain_mm_per_V);
    EXPECT_DOUBLE_EQ(f.conditioning.minCurrent_A, d.conditioning.minCurrent_A);
    EXPECT_DOUBLE_EQ(f.limits.maxVoltage_V, d.limits.maxVoltage_V);
    EXPECT_DOUBLE_EQ(f.limits.maxCurrent_A, d.limits.maxCurrent_A);
    EXPECT_DOUBLE_EQ(f.limits.maxWireTemperature_C, d.limits.maxWireTemperature_C);
    EXPECT_DOUBLE_EQ(f.limits.minWireResistance_ohm, d.limits.minWireResistance_ohm);
    EXPECT_DOUBLE_EQ(f.limits.hostStall_s, d.limits.hostStall_s);
    EXPECT_DOUBLE_EQ(f.limits.thermal.heatCapacity_J_per_K, d.limits.thermal.heatCapacity_J_per_K);
    EXPECT_DOUBLE_EQ(f.limits.thermal.conductance_W_per_K, d.limits.thermal.conductance_W_per_K);
    EXPECT_DOUBLE_EQ(f.limits.thermal.hysteresis_C, d.limits.thermal.hysteresis_C);
    EXPECT_EQ(f.simulation.params, d.simulation.params);
    EXPECT_EQ(f.simulation.system, d.simulation.system);
    EXPECT_DOUBLE_EQ(f.simulation.noiseVT_V, d.simulation.noiseVT_V);
    EXPECT_DOUBLE_EQ(f.simulation.noiseVsma_V, d.simulation.noiseVsma_V);
    EXPECT_DOUBLE_EQ(f.simulation.noiseLaser_V, d.simulation.noiseLaser_V);
    EXPECT_EQ(f.simulation.quantize, d.simulation.quantize);
    EXPECT_EQ(f.simulation.adcAveraging, d.simulation.adcAveraging);
    EXPECT_EQ(f.simulation.seed, d.simulation.seed);
    EXPECT_DOUBLE_EQ(f.simulation.driveTau_s, d.simulation.driveTau_s);
}

TEST(RigConfig, ThesisArduinoFileDescribesTheChapter7Rig) {
    const RigConfig c = loadRigConfig(std::string(SMA_RIG_DIR) + "/thesis-arduino.json");
    EXPECT_EQ(c.daqKind, RigConfig::DaqKind::Arduino);
    EXPECT_EQ(c.daq.port, "/dev/ttyACM0");
    EXPECT_EQ(c.daq.usb.vendorId, 0x2341);
    EXPECT_EQ(c.daq.baud, 250000);
}

// docs/decisions.md 42: the on-board ekf-explicit unless the file says otherwise, where the board
// runs it (up to 100 Hz).
TEST(RigConfig, TheOnboardEstimatorDefaultsToEkfExplicitUpTo100Hz) {
    const RigConfig arduino = loadRigConfig(std::string(SMA_RIG_DIR) + "/thesis-arduino.json");
    EXPECT_EQ(arduino.daq.onboard, SerialDaqConfig::Onboard::EkfExplicit);
    EXPECT_TRUE(arduino.onboardDefaulted);
    const RigConfig fast = parseRigConfig(sma::json::parse(R"({"name": "x", "daq": {"type": "arduino", "port": "/dev/ttyACM0", "rate_Hz": 200}})"), "x.json");
    EXPECT_EQ(fast.daq.onboard, SerialDaqConfig::Onboard::None);
    const RigConfig off = parseRigConfig(sma::json::parse(R"({"name": "x", "daq": {"onboard_estimator": "none"}})"), "x.json");
    EXPECT_EQ(off.daq.onboard, SerialDaqConfig::Onboard::None);
    EXPECT_FALSE(off.onboardDefaulted);
    const RigConfig aug = parseRigConfig(sma::json::parse(R"({"name": "x", "daq": {"onboard_estimator": "ekf-aug"}})"), "x.json");
    EXPECT_EQ(aug.daq.onboard, SerialDaqConfig::Onboard::EkfAug);
    EXPECT_NE(expectError(R"({"name": "x", "daq": {"onboard_estimator": "ukf"}})").find("daq.onboard_estimator: must be one of"),
              std::string::npos);
}

TEST(RigConfig, UnknownFieldsAreErrorsNamingFileAndPath) {
    EXPECT_EQ(expectError(R"({"name": "x", "conditioning": {"R0": 5}})"), "bad.json: conditioning.R0: unknown field");
    EXPECT_EQ(expectError(R"({"name": "x", "colour": "red"})"), "bad.json: colour: unknown field");
}

TEST(RigConfig, OutOfRangeValuesNameTheFieldAndTheValue) {
    const std::string e = expectError(R"({"name": "x", "conditioning": {"R0_ohm": -1}})");
    EXPECT_NE(e.find("bad.json: conditioning.R0_ohm: must be > 0"), std::string::npos) << e;
    EXPECT_NE(e.find("got -1"), std::string::npos) << e;
    EXPECT_NE(expectError(R"({"name": "x", "limits": {"max_current_A": "1"}})").find("limits.max_current_A: must be a number"),
              std::string::npos);
}

TEST(RigConfig, TheSimulatedWireCanBeSetOffItsParameterSet) {
    const RigConfig c = parseRigConfig(
        sma::json::parse(R"({"name": "x", "simulation": {"h_scale": 0.9, "cv_scale": 1.1, "T_shift_C": 5,
                                                        "R_series_ohm": 0.2, "stiffness_scale": 1.05}})"),
        "off.json");
    const sma::ModelAdjust& d = c.simulation.deviation;
    EXPECT_EQ(d.hScale, 0.9);
    EXPECT_EQ(d.cvScale, 1.1);
    EXPECT_EQ(d.dTtr_C, 5.0);
    EXPECT_EQ(d.Rseries_ohm, 0.2);
    EXPECT_EQ(d.stiffScale, 1.05);
    EXPECT_NE(expectError(R"({"name": "x", "simulation": {"stiffness_scale": 0}})").find("simulation.stiffness_scale (0) must be in (0, 10]"),
              std::string::npos);
    EXPECT_NE(expectError(R"({"name": "x", "simulation": {"T_shift_C": 80}})").find("simulation.T_shift_C (80) must be within ±50 °C"),
              std::string::npos);
}

TEST(RigConfig, RefusesRatesTheFirmwareCannotPace) {
    EXPECT_NE(expectError(R"({"name": "x", "daq": {"rate_Hz": 300}})").find("daq.rate_Hz"), std::string::npos);
    EXPECT_NE(expectError(R"({"name": "x", "daq": {"rate_Hz": 1000}})").find("daq.rate_Hz"), std::string::npos);
    EXPECT_NO_THROW(parseRigConfig(sma::json::parse(R"({"name": "x", "daq": {"rate_Hz": 500}})"), "ok.json"));
}

TEST(RigConfig, RefusesIncompleteDeviceDescriptions) {
    EXPECT_NE(expectError(R"({"name": "x", "daq": {"type": "arduino"}})").find("daq.port"), std::string::npos);
    EXPECT_NE(expectError(R"({"name": "x", "drive": {"mode": "scpi"}})").find("drive.scpi.port"), std::string::npos);
    EXPECT_NE(expectError(R"({"name": "x", "daq": {"type": "dspace"}})").find("must be one of"), std::string::npos);
    EXPECT_NE(expectError(R"({"description": "no name"})").find("name: is required"), std::string::npos);
    EXPECT_NE(expectError(R"({"name": "x", "daq": {"usb": {"vid": "xyz"}}})").find("daq.usb.vid"), std::string::npos);
}

TEST(RigConfig, RefusesAVoltageLimitTheAnalogDriveCannotReach) {
    const std::string e = expectError(R"({"name": "x", "limits": {"max_voltage_V": 25}})");
    EXPECT_NE(e.find("limits.max_voltage_V"), std::string::npos) << e;
}

TEST(RigConfig, FileErrorsNameTheFileLineAndColumn) {
    const auto path = std::filesystem::temp_directory_path() / "sma_bad_rig.json";
    std::ofstream(path) << "{\n  \"name\": \"x\",\n  \"daq\": {,}\n}\n";
    try {
        loadRigConfig(path.string());
        FAIL() << "accepted";
    } catch (const RigConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(path.string() + ":3:"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
}

TEST(RigConfig, TheSensingVoltageIsOffByDefaultAndRangeChecked) {
    EXPECT_EQ(defaultSimulatedRig().senseVoltage_V, 0.0);
    const RigConfig c = parseRigConfig(sma::json::parse(R"({"name": "x", "drive": {"sense_voltage_V": 1.5}})"), "x");
    EXPECT_DOUBLE_EQ(c.senseVoltage_V, 1.5);
    EXPECT_NE(expectError(R"({"name": "x", "drive": {"sense_voltage_V": -0.1}})").find("drive.sense_voltage_V"),
              std::string::npos);
    // More than 3 V would heat the wire rather than sense it.
    EXPECT_NE(expectError(R"({"name": "x", "drive": {"sense_voltage_V": 3.5}})").find("(got 3.5)"), std::string::npos);
    EXPECT_NE(expectError(R"({"name": "x", "drive": {"sense_voltage_V": 2}, "limits": {"max_voltage_V": 1.5}})")
                  .find("exceeds limits.max_voltage_V"),
              std::string::npos);
}

TEST(RigConfig, TheSimulatedAdcAveragesLikeTheFirmwareUnlessTurnedOff) {
    EXPECT_TRUE(defaultSimulatedRig().simulation.adcAveraging);
    const RigConfig c =
        parseRigConfig(sma::json::parse(R"({"name": "x", "simulation": {"adc_averaging": false}})"), "x");
    EXPECT_FALSE(c.simulation.adcAveraging);
    EXPECT_NE(expectError(R"({"name": "x", "simulation": {"adc_averaging": 1}})").find("simulation.adc_averaging"),
              std::string::npos);
}

TEST(RigConfig, ARigFileMustBeARegularFileOfAtMost16MBAndIsRefusedAtOnceNamingIt) {
    char tmpl[] = "/tmp/sma-rig-XXXXXX";
    const std::filesystem::path dir = ::mkdtemp(tmpl);
    const std::string fifo = (dir / "pipe").string();
    ::mkfifo(fifo.c_str(), 0600);
    const std::string big = (dir / "big.json").string();
    std::ofstream(big).close();
    std::filesystem::resize_file(big, std::uintmax_t(17) << 20); // sparse: 17 MB on paper
    for (const auto& [path, what] : std::vector<std::pair<std::string, std::string>>{
             {"/dev/zero", "character device"}, {fifo, "FIFO"}, {dir.string(), "directory"}, {big, "is larger than"}}) {
        const auto t0 = std::chrono::steady_clock::now();
        try {
            loadRigConfig(path);
            ADD_FAILURE() << path << " was accepted";
        } catch (const RigConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0) << path;
    }
    std::filesystem::remove_all(dir);
}
