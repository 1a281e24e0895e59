#include "devices/rig/rig_config.h"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "io/input_file.h"
#include "io/number_format.h"
#include "json/json_fields.h"

namespace sma::dev {
namespace {

// Reads one JSON object strictly: every key must be known (a typo is an error,
// not a silently ignored setting), every value typed and in range. Messages
// name the file and the dotted field path.
class Fields {
public:
    Fields(const json::Value* v, std::string path, const std::string& file)
        : v_(v), path_(std::move(path)), file_(file),
          reader_([&file](const std::string& field, const std::string& what) {
              throw RigConfigError(file + ": " + field + ": " + what);
          }) {
        if (v_ && !v_->isObject()) fail(path_, "must be an object");
    }
    ~Fields() noexcept(false) {
        if (!v_ || std::uncaught_exceptions() > 0) return;
        reader_.rejectUnknown(v_, path_, used_, "unknown field");
    }

    double number(const char* key, double def, double lo, double hi, bool loOpen = false) {
        const std::optional<double> x = reader_.number(get(key), path_, key);
        if (!x) return def;
        const double d = *x;
        if (!std::isfinite(d) || d < lo || d > hi || (loOpen && d == lo))
            fail(join(key), std::string("must be ") + (loOpen ? "> " : ">= ") + formatBrief(lo) + " and <= " +
                                formatBrief(hi) + " (got " + formatBrief(d) + ")");
        return d;
    }
    int integer(const char* key, int def, int lo, int hi) {
        const double d = number(key, def, lo, hi);
        if (d != std::floor(d)) fail(join(key), "must be a whole number");
        return int(d);
    }
    bool boolean(const char* key, bool def) { return reader_.boolean(get(key), path_, key).value_or(def); }
    std::string string(const char* key, const std::string& def) {
        return reader_.string(get(key), path_, key).value_or(def);
    }
    std::string choice(const char* key, const std::string& def, std::initializer_list<const char*> allowed) {
        const std::string s = string(key, def);
        std::string list;
        for (const char* a : allowed) {
            if (s == a) return s;
            list += list.empty() ? "" : ", ";
            list += std::string("\"") + a + "\"";
        }
        fail(join(key), "must be one of " + list + " (got \"" + excerpt(s) + "\")");
    }
    quint16 hex16(const char* key) {
        const std::string s = string(key, "");
        if (s.empty()) return 0;
        char* end = nullptr;
        const unsigned long v = std::strtoul(s.c_str(), &end, 16);
        if (*end || v > 0xFFFF) fail(join(key), "must be a 4-digit hex id like \"2341\" (got \"" + excerpt(s) + "\")");
        return quint16(v);
    }
    const json::Value* object(const char* key) { return reader_.object(get(key), path_, key); }
    std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throw RigConfigError(file_ + ": " + field + ": " + what);
    }

private:
    // The object itself, recording that `key` is a known field.
    const json::Value* get(const char* key) {
        used_.insert(key);
        return v_;
    }
    const json::Value* v_;
    std::string path_;
    const std::string& file_;
    json::FieldReader reader_;
    std::set<std::string> used_;
};

void readConditioning(Fields&& f, ConditioningConfig& c) {
    c.R0_ohm = f.number("R0_ohm", c.R0_ohm, 0, 1e6, true);
    c.adcReference_V = f.number("adc_reference_V", c.adcReference_V, 0, 100, true);
    c.adcFullScale_counts = f.number("adc_full_scale_counts", c.adcFullScale_counts, 1, 1 << 24);
    c.dividerVT = f.number("divider_VT", c.dividerVT, 1, 1000);
    c.dividerVsma = f.number("divider_Vsma", c.dividerVsma, 1, 1000);
    c.laserGain_mm_per_V = f.number("laser_gain_mm_per_V", c.laserGain_mm_per_V, -1e6, 1e6);
    c.laserV0_V = f.number("laser_V0_V", c.laserV0_V, -100, 100);
    c.laserZeroAtStart = f.boolean("laser_zero_at_start", c.laserZeroAtStart);
    c.laserZeroSamples = f.integer("laser_zero_samples", c.laserZeroSamples, 1, 100000);
    c.minCurrent_A = f.number("min_current_A", c.minCurrent_A, 0, 10, true);
    c.channelNoise_V = f.number("channel_noise_V", c.channelNoise_V, 0, 10);
    c.minReadingCounts = f.number("min_reading_counts", c.minReadingCounts, 0, 1 << 24);
    c.maxRelativeSdR = f.number("max_relative_sd_R", c.maxRelativeSdR, 0, 1e6, true);
}

void readLimits(Fields&& f, LimitsConfig& l, const std::string& file) {
    l.maxVoltage_V = f.number("max_voltage_V", l.maxVoltage_V, 0, 1000, true);
    l.maxCurrent_A = f.number("max_current_A", l.maxCurrent_A, 0, 100, true);
    l.maxWireTemperature_C = f.number("max_wire_temperature_C", l.maxWireTemperature_C, -50, 1000);
    l.minWireResistance_ohm = f.number("min_wire_resistance_ohm", l.minWireResistance_ohm, 0, 1e6);
    l.hostStall_s = f.number("host_stall_s", l.hostStall_s, 0.05, 60);
    Fields t(f.object("thermal"), f.join("thermal"), file);
    l.thermal.heatCapacity_J_per_K = t.number("heat_capacity_J_per_K", l.thermal.heatCapacity_J_per_K, 0, 1e6, true);
    l.thermal.conductance_W_per_K = t.number("conductance_W_per_K", l.thermal.conductance_W_per_K, 0, 1e6, true);
    l.thermal.ambient_C = t.number("ambient_C", l.thermal.ambient_C, -50, 100);
    l.thermal.hysteresis_C = t.number("hysteresis_C", l.thermal.hysteresis_C, 0, 100);
    if (l.thermal.ambient_C >= l.maxWireTemperature_C)
        f.fail(f.join("max_wire_temperature_C"), "must be above thermal.ambient_C");
}

// The "daq" section: which DAQ, its port or USB identity, rate and timeouts.
void readDaq(Fields& top, const std::string& file, RigConfig& c) {
    Fields daq(top.object("daq"), "daq", file);
    const std::string kind = daq.choice("type", "simulated", {"simulated", "arduino"});
    c.daqKind = kind == "arduino" ? RigConfig::DaqKind::Arduino : RigConfig::DaqKind::Simulated;
    c.daq.port = QString::fromStdString(daq.string("port", ""));
    c.daq.baud = daq.integer("baud", c.daq.baud, 1, 4000000);
    c.rateHz = daq.number("rate_Hz", c.rateHz, 10, 500);
    const long r = std::lround(c.rateHz);
    if (std::abs(c.rateHz - double(r)) > 1e-9 || 1000 % r != 0)
        daq.fail("daq.rate_Hz", "must divide 1000 Hz (10, 20, 25, 40, 50, 100, 125, 200, 250, 500)");
    c.daq.bootTimeout_ms = daq.integer("boot_timeout_ms", c.daq.bootTimeout_ms, 0, 10000);
    c.daq.silenceTimeout_ms = daq.integer("silence_timeout_ms", c.daq.silenceTimeout_ms, 20, 10000);
    // ekf-explicit by default where the firmware runs it (up to 100 Hz): its step fits the period
    // with no sample lost (docs/devices.md, "The on-board EKF"; docs/decisions.md); firmware before
    // 1.2 ignores the request. ekf-aug (up to ~5.9 ms a step, none skipped on the thesis
    // waveforms in simavr) stays opt-in: its agreement with the host depends on the ADC's timing
    // at a zone entry (docs/decisions.md 42, 46).
    const char* onboardDefault = c.rateHz <= SerialDaqConfig::kOnboardMaxRateHz ? "ekf-explicit" : "none";
    c.onboardDefaulted = daq.string("onboard_estimator", "").empty();
    const std::string onboard = daq.choice("onboard_estimator", onboardDefault, {"none", "ekf-explicit", "ekf-aug"});
    c.daq.onboard = onboard == "none"      ? SerialDaqConfig::Onboard::None
                    : onboard == "ekf-aug" ? SerialDaqConfig::Onboard::EkfAug
                                           : SerialDaqConfig::Onboard::EkfExplicit;
    {
        Fields usb(daq.object("usb"), "daq.usb", file);
        c.daq.usb.vendorId = usb.hex16("vid");
        c.daq.usb.productId = usb.hex16("pid");
        c.daq.usb.serialNumber = QString::fromStdString(usb.string("serial", ""));
    }
    if (c.daqKind == RigConfig::DaqKind::Arduino && c.daq.port.isEmpty() && !c.daq.usb.isSet())
        daq.fail("daq.port", "an arduino DAQ needs a port or a usb identity");
}

// drive.scpi: the programmable supply's port, pacing, resolution and protection.
void readScpi(Fields& drive, const std::string& file, RigConfig& c) {
    Fields s(drive.object("scpi"), "drive.scpi", file);
    c.scpi.port = QString::fromStdString(s.string("port", ""));
    c.scpi.baud = s.integer("baud", c.scpi.baud, 1, 4000000);
    c.scpi.minCommandInterval_ms = s.integer("min_command_interval_ms", c.scpi.minCommandInterval_ms, 0, 10000);
    c.scpi.voltageResolution_V = s.number("voltage_resolution_V", c.scpi.voltageResolution_V, 0, 10);
    c.scpi.maxUpdateRate_Hz = s.number("max_update_rate_Hz", c.scpi.maxUpdateRate_Hz, 0, 1000, true);
    c.scpi.timeout_ms = s.integer("timeout_ms", c.scpi.timeout_ms, 10, 60000);
    c.scpi.currentLimit_A = s.number("current_limit_A", c.scpi.currentLimit_A, 0, 100, true);
    const double ovp = s.number("ovp_V", -1, -1, 1000); // -1 / absent: not used
    if (ovp >= 0) c.scpi.ovp_V = ovp;
    c.scpi.ocp = s.boolean("ocp", c.scpi.ocp);
    c.scpi.measureInterval_ms = s.integer("measure_interval_ms", c.scpi.measureInterval_ms, 20, 60000);
}

// The "simulation" section: the simulated rig's wire, its deviation from the set, noise and pacing.
void readSimulation(Fields& top, const std::string& file, RigConfig& c) {
    Fields sim(top.object("simulation"), "simulation", file);
    c.simulation.params = sim.string("params", c.simulation.params);
    c.simulation.system = sim.choice("system", c.simulation.system, {"spring", "beam"});
    // Read as plain numbers; their ranges are validateDeviation's (one place for the CLI, the
    // GUI's Rig tab and the session), named here with file and section.
    ModelAdjust& dev = c.simulation.deviation;
    constexpr double inf = std::numeric_limits<double>::infinity();
    dev.hScale = sim.number("h_scale", dev.hScale, -inf, inf);
    dev.cvScale = sim.number("cv_scale", dev.cvScale, -inf, inf);
    dev.dTtr_C = sim.number("T_shift_C", dev.dTtr_C, -inf, inf);
    dev.Rseries_ohm = sim.number("R_series_ohm", dev.Rseries_ohm, -inf, inf);
    dev.stiffScale = sim.number("stiffness_scale", dev.stiffScale, -inf, inf);
    if (const auto bad = validateDeviation(dev); !bad.empty())
        throw RigConfigError(file + ": simulation." + bad.front());
    c.simulation.noiseVT_V = sim.number("noise_VT_V", c.simulation.noiseVT_V, 0, 10);
    c.simulation.noiseVsma_V = sim.number("noise_Vsma_V", c.simulation.noiseVsma_V, 0, 10);
    c.simulation.noiseLaser_V = sim.number("noise_laser_V", c.simulation.noiseLaser_V, 0, 10);
    c.simulation.quantize = sim.boolean("quantize", c.simulation.quantize);
    c.simulation.adcAveraging = sim.boolean("adc_averaging", c.simulation.adcAveraging);
    c.simulation.realTime = sim.boolean("real_time", c.simulation.realTime);
    c.simulation.speed = sim.number("speed", c.simulation.speed, 0.01, 1000);
    c.simulation.seed = std::uint64_t(sim.number("seed", double(c.simulation.seed), 0, 9007199254740992.0));
    c.simulation.substep_s = sim.number("substep_s", c.simulation.substep_s, 1e-6, 0.1);
    c.simulation.driveTau_s = sim.number("drive_tau_s", c.simulation.driveTau_s, 0, 1);
}

} // namespace

RigConfig parseRigConfig(const json::Value& doc, const std::string& file) {
    RigConfig c;
    c.source = file;
    Fields top(&doc, "", file);
    c.name = top.string("name", "");
    if (c.name.empty()) top.fail("name", "is required");
    c.description = top.string("description", "");
    top.string("format", "sma-rig-1"); // reserved for later versions

    readDaq(top, file, c);
    Fields drive(top.object("drive"), "drive", file);
    c.drive = drive.choice("mode", "analog", {"analog", "scpi"}) == "scpi" ? DriveMode::Scpi : DriveMode::Analog;
    c.analog.gain = drive.number("analog_gain", c.analog.gain, 0, 1000, true);
    c.analog.fullScale_V = drive.number("output_full_scale_V", c.analog.fullScale_V, 0, 100, true);
    readScpi(drive, file, c);
    if (c.drive == DriveMode::Scpi && c.scpi.port.isEmpty()) drive.fail("drive.scpi.port", "is required in scpi mode");

    readConditioning(Fields(top.object("conditioning"), "conditioning", file), c.conditioning);
    readLimits(Fields(top.object("limits"), "limits", file), c.limits, file);
    if (c.drive == DriveMode::Analog && c.limits.maxVoltage_V > c.analog.gain * c.analog.fullScale_V)
        top.fail("limits.max_voltage_V", "exceeds what the analog drive can produce (analog_gain × output_full_scale_V)");
    // At most 3 V across wire + R0: on the thesis rig 2.4 V, 0.29 W into the 20 ohm wire, about
    // 12 °C of steady self-heating (G = 0.023 W/K): a sensing current, far from As. More would heat.
    c.senseVoltage_V = drive.number("sense_voltage_V", c.senseVoltage_V, 0, 3);
    if (c.senseVoltage_V > c.limits.maxVoltage_V)
        drive.fail("drive.sense_voltage_V", "exceeds limits.max_voltage_V");

    readSimulation(top, file, c);
    // The simulated rig knows its own noise, so its samples carry var(R) unless the file says otherwise.
    if (c.daqKind == RigConfig::DaqKind::Simulated && !std::isfinite(c.conditioning.channelNoise_V))
        c.conditioning.channelNoise_V = std::max(c.simulation.noiseVT_V, c.simulation.noiseVsma_V);
    return c;
}

RigConfig loadRigConfig(const std::string& path) {
    json::Value doc;
    try {
        doc = json::parseFile(path, InputKind::RigFile);
    } catch (const std::exception& e) {
        throw RigConfigError(e.what()); // already "<path>:<line>:<col>: ..." or names the file
    }
    return parseRigConfig(doc, path);
}

RigConfig defaultSimulatedRig() {
    json::Value doc;
    doc.set("name", "simulated");
    doc.set("description", "In-process thesis spring rig driven by the plant simulator");
    return parseRigConfig(doc, "<built-in simulated rig>");
}

} // namespace sma::dev
