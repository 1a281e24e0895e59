#include "app/session/rig_builder.h"

#include <QFileInfo>

#include <algorithm>
#include <stdexcept>
#include <cmath>

#include "devices/rig/rig_config.h"
#include "devices/factory/rig_factory.h"
#include "devices/rig/safety_limiter.h"

namespace sma::app {

BuiltRig buildRig(const RigChoice& c, const SimulatedPlant& plant) {
    BuiltRig out;
    if (c.kind == RigChoice::Kind::Replay) {
        out.rig = dev::makeReplayRig(c.replayFile, std::clamp(c.speed, 0.1, 100.0));
        out.replay = true;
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
        if (!QFileInfo::exists(QString::fromStdString(c.rigFile)))
            throw std::runtime_error("rig file '" + c.rigFile + "' does not exist");
        cfg = dev::loadRigConfig(c.rigFile);
        out.configName = c.rigFile;
        out.configJson = json::parseFile(c.rigFile, InputKind::RigFile);
    }
    // The interlock's heat balance is the wire the session estimates (its set and system).
    if (plant.params) cfg.limits.thermal.wire = dev::wireThermalModel(*plant.params, plant.system.value_or(SystemKind::Spring));
    if (!c.daqPort.empty()) cfg.daq.port = QString::fromStdString(c.daqPort);
    if (!c.psuPort.empty()) cfg.scpi.port = QString::fromStdString(c.psuPort);
    if (c.daqBaud > 0) cfg.daq.baud = c.daqBaud;
    if (c.onboardEstimate && cfg.daq.onboard == dev::SerialDaqConfig::Onboard::None)
        cfg.daq.onboard = dev::SerialDaqConfig::Onboard::EkfExplicit;
    if (c.rateHz > 0) cfg.rateHz = c.rateHz;
    if (cfg.daqKind == dev::RigConfig::DaqKind::Simulated) {
        cfg.simulation.realTime = !c.asFastAsPossible;
        cfg.simulation.speed = c.speed > 0 && std::isfinite(c.speed) ? c.speed : 1.0;
    }
    out.maxVoltage_V = cfg.limits.maxVoltage_V;
    out.senseVoltage_V = cfg.senseVoltage_V;
    out.simulated = cfg.daqKind == dev::RigConfig::DaqKind::Simulated;
    out.rig = dev::makeRig(cfg);
    return out;
}

} // namespace sma::app
