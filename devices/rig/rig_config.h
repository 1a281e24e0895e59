#pragma once
// Everything that describes one rig, read from a JSON rig file
// (resources/rigs/*.json, docs/devices.md) and validated field by field. A
// RigConfig is a plain value: devices and the rig take copies (snapshots).
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "devices/daq/serial_daq_config.h"
#include "devices/psu/supply_config.h"
#include "json/json_value.h"
#include "model/material_params.h"
#include "model/wire_deviation.h"

namespace sma::dev {

// "rigs/x.json: conditioning.R0_ohm: must be > 0 (got -1)"
struct RigConfigError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The thesis signal chain (4.1, 4.2, 7.4).
struct ConditioningConfig {
    double R0_ohm = 5.0;               // divider reference resistor (4.2)
    double adcReference_V = 5.0;       // ADC full-scale voltage (AVcc on the Uno)
    double adcFullScale_counts = 1024; // 2^bits: V = counts · ref / full scale
    double dividerVT = 2.0;            // V_T reaches the ADC divided by this (7.4)
    double dividerVsma = 2.0;          // V_SMA likewise
    double laserGain_mm_per_V = 25.0;  // (4.1)
    double laserV0_V = 1.0;            // (4.1), used unless laserZeroAtStart
    bool laserZeroAtStart = true;      // V0 = mean of the first laserZeroSamples samples
    int laserZeroSamples = 10;
    // Below this current R (4.2) is NaN: 0/0 at 0 V (one ADC step of divider current is 2 mA
    // on the thesis rig: 9.8 mV / 5 ohm; its noise calibration runs at 0.1 V, 4 mA).
    double minCurrent_A = 2e-3;
    // Below this many ADC steps on the V_SMA divider the reading sits on the quantisation floor
    // (0 counts gives R = 0 ohm): R is NaN there too.
    double minReadingCounts = 2;
    // sd of one reading of V_T or V_SMA, wire-side volts, noise only (the ADC's quantisation is
    // added from its resolution). When known, every sample carries var(R) by propagation
    // through (4.2) and the filters weight it accordingly: sd(R) grows as 1/V_T. NaN: unknown,
    // the filter's own r is used. The simulated rig derives it from its noise settings.
    double channelNoise_V = std::numeric_limits<double>::quiet_NaN();
    // With the noise known, R whose propagated sd exceeds this fraction of R is NaN: (4.2) is a
    // ratio with a noisy denominator (V_T - V_SMA), heavy-tailed and biased once that denominator
    // is a few noise sd, where a variance no longer describes it (about 0.8 V on the thesis rig).
    double maxRelativeSdR = 0.1;
};

// How the heating voltage is produced.
enum class DriveMode {
    Analog, // DAQ output → RC → inverting op-amp → supply analog input (thesis 7.2), gain 4
    Scpi,   // supply set-point over SCPI
};

// The wire's own lumped heat balance (2.39), Cv V_m dT/dt = V_SMA·I − h(T) A_surf (T − T_amb),
// from the active parameter set and bias system (wireThermalModel(), safety_limiter.h). The
// session always hands it to the rig: the beam's 0.2 mm wire is not the spring's.
struct WireThermalModel {
    double heatCapacity_J_per_K = 0;  // the lower phase's Cv × V_m: a smaller C heats faster
    double surface_mm2 = 0;           // A_surf = π d L
    ConvectionParams convection;      // the system's h(T); the lower (cooling) set of 4.3
    double ambient_C = 25.0;
};

// A first-order wire-temperature estimate for the interlock only, independent
// of the filters: C dT/dt = V_SMA·I − G (T − T_amb) with the measured power.
struct ThermalEstimateConfig {
    double heatCapacity_J_per_K = 0.0166; // ≈ Cv·V_m of the thesis spring wire (250 mm, Ø 0.125 mm)
    double conductance_W_per_K = 0.023;   // ≈ h0·A_surf (2.39); linear, so hot wires are overestimated
    double ambient_C = 25.0;
    double hysteresis_C = 5.0;            // heating allowed again below max − hysteresis
    // When set (the session sets it from its parameter set), used instead of the fixed C and G.
    std::optional<WireThermalModel> wire;
};

struct LimitsConfig {
    double maxVoltage_V = 10.0;         // set-point across wire + R0
    double maxCurrent_A = 1.5;
    double maxWireTemperature_C = 150.0;
    double minWireResistance_ohm = 10.0; // worst case for the current limit before R is measured
    // The application must take the rig's samples at least this often while it runs, or the
    // rig's I/O thread sets the heating to 0 V by itself (RigProcessor). Short: a hung
    // application holds the waveform's last voltage, and at the 10 V limit the thesis wire heats
    // by up to ~190 °C/s (3.2 W into C = 0.0166 J/K, before convection).
    double hostStall_s = 0.5;
    ThermalEstimateConfig thermal;
};

struct SimulationConfig {
    std::string params = "thesis-table-3.1"; // core parameter set (name or file)
    std::optional<MaterialParams> paramsSet;  // the set itself, when the app hands one over (wins)
    std::string system = "spring";
    // How the simulated wire differs from `params` (h_scale, cv_scale, T_shift_C, R_series_ohm,
    // stiffness_scale): a "true" wire that is not the filter's model.
    ModelAdjust deviation;
    double noiseVT_V = 0.01, noiseVsma_V = 0.01, noiseLaser_V = 0.0005; // sd at the sensor, volts
    bool quantize = true;  // 10-bit ADC counts
    // Average n conversions per channel as firmware 1.1 does for a host that asks (all of ours):
    // n from the rate (fw_oversample.h), the mean to 0.1 count. false: one conversion (firmware 1.0).
    bool adcAveraging = true;
    bool realTime = true;  // false: as fast as possible
    double speed = 1.0;    // ×speed real time when realTime
    std::uint64_t seed = 1;
    double substep_s = 1e-3;
    // Time constant of the analog drive's RC low-pass between the DAQ's PWM and the supply
    // (thesis 7.2, docs/devices.md: 10 kOhm / 1 uF, a 16 Hz corner). 0: an ideal step.
    double driveTau_s = 0.01;
};

struct RigConfig {
    std::string name;
    std::string description;
    std::string source; // file it came from, for messages
    enum class DaqKind { Arduino, Simulated } daqKind = DaqKind::Simulated;
    SerialDaqConfig daq;
    // daq.onboard_estimator was not given: daq.onboard is the default, which a faster rate set
    // later (the command line's) turns off again (the firmware runs its EKF up to 100 Hz).
    bool onboardDefaulted = false;
    double rateHz = 100.0;
    DriveMode drive = DriveMode::Analog;
    // drive.sense_voltage_V: while a heating program plays (not held, not past its end), the
    // drive never goes below this, so R (4.2) stays measurable while the wire cools. 0: off.
    // Never on stop, E-STOP, fault, host stall, the temperature latch or a manual set-point
    // (RigProcessor). Its heat, V²/R, is in the plant's heat balance (2.39) like any drive.
    double senseVoltage_V = 0.0;
    AnalogDriveConfig analog;
    ScpiConfig scpi;
    ConditioningConfig conditioning;
    LimitsConfig limits;
    SimulationConfig simulation;
};

RigConfig parseRigConfig(const json::Value& doc, const std::string& sourceName);
RigConfig loadRigConfig(const std::string& path);        // file errors name the file, line and column
RigConfig defaultSimulatedRig();                        // the built-in default device

} // namespace sma::dev
