#include "app/session/rig_builder.h"

#include <QFileInfo>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "app/session/rig_files.h"
#include "devices/rig/rig_config.h"
#include "devices/factory/rig_factory.h"
#include "devices/rig/safety_limiter.h"
#include "io/recording_format.h"

namespace sma::app {

bool recordingHasTruth(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line == "\r") continue;
        std::set<std::string> names; // the column header: the first line that is not a comment
        std::istringstream cols(line);
        for (std::string n; std::getline(cols, n, ',');) {
            n.erase(0, n.find_first_not_of(" \t"));
            n.erase(n.find_last_not_of(" \t\r") + 1);
            names.insert(n);
        }
        return std::all_of(recording_columns::truth.begin(), recording_columns::truth.end(),
                           [&](std::string_view c) { return names.count(std::string(c)) > 0; });
    }
    return false;
}

BuiltRig buildRig(const RigChoice& c, const SimulatedPlant& plant) {
    BuiltRig out;
    if (c.kind == RigChoice::Kind::Replay) {
        out.rig = dev::makeReplayRig(c.replayFile, std::clamp(c.speed, 0.1, 100.0));
        out.replay = true;
        out.replayTruth = recordingHasTruth(c.replayFile);
        out.configName = c.replayFile;
        return out;
    }
    dev::RigConfig cfg;
    if (c.kind == RigChoice::Kind::Simulated) {
        cfg = dev::defaultSimulatedRig();
        out.configName = "simulated";
        if (plant.system) cfg.simulation.system = toString(*plant.system);
        if (plant.params) cfg.simulation.paramsSet = plant.params;
        cfg.simulation.deviation = c.plantDeviation;  // checked with the settings (SessionSettings::problems)
    } else {
        const std::string file = resolveRigFile(c.rigFile);  // a bare name: an installed rig file
        if (!QFileInfo::exists(QString::fromStdString(file)))
            throw std::runtime_error("rig file '" + c.rigFile + "' does not exist");
        cfg = dev::loadRigConfig(file);
        out.configName = file;
        out.configJson = json::parseFile(file, InputKind::RigFile);
    }
    // The interlock's heat balance is the wire the session estimates (its set and system).
    if (plant.params) cfg.limits.thermal.wire = dev::wireThermalModel(*plant.params, plant.system.value_or(SystemKind::Spring));
    if (!c.daqPort.empty()) cfg.daq.port = QString::fromStdString(c.daqPort);
    if (!c.psuPort.empty()) cfg.scpi.port = QString::fromStdString(c.psuPort);
    if (c.daqBaud > 0) cfg.daq.baud = c.daqBaud;
    if (c.onboardEstimate && cfg.daq.onboard == dev::SerialDaqConfig::Onboard::None)
        cfg.daq.onboard = dev::SerialDaqConfig::Onboard::EkfExplicit;
    if (c.rateHz > 0) cfg.rateHz = c.rateHz;
    if (cfg.onboardDefaulted && !c.onboardEstimate && cfg.rateHz > dev::SerialDaqConfig::kOnboardMaxRateHz)
        cfg.daq.onboard = dev::SerialDaqConfig::Onboard::None;  // the default only where the board runs it
    if (cfg.daqKind == dev::RigConfig::DaqKind::Simulated) {
        cfg.simulation.realTime = !c.asFastAsPossible;
        cfg.simulation.speed = c.speed > 0 && std::isfinite(c.speed) ? c.speed : 1.0;
    }
    out.maxVoltage_V = cfg.limits.maxVoltage_V;
    out.senseVoltage_V = cfg.senseVoltage_V;
    out.R0_ohm = cfg.conditioning.R0_ohm;
    out.maxCurrent_A = cfg.limits.maxCurrent_A;
    out.maxWireTemperature_C = cfg.limits.maxWireTemperature_C;
    out.simulated = cfg.daqKind == dev::RigConfig::DaqKind::Simulated;
    out.rig = dev::makeRig(cfg);
    return out;
}

} // namespace sma::app
