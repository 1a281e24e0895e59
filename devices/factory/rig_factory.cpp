#include "devices/factory/rig_factory.h"

#include "devices/daq/serial_daq.h"
#include "devices/psu/scpi_power_supply.h"
#include "devices/replay/replay_rig.h"
#include "devices/simulated/simulated_daq.h"

namespace sma::dev {

std::unique_ptr<InstrumentRig> makeRig(const RigConfig& config) {
    std::unique_ptr<DaqDevice> daq;
    if (config.daqKind == RigConfig::DaqKind::Arduino) daq = std::make_unique<SerialDaq>(config.daq);
    else daq = std::make_unique<SimulatedDaq>(config);
    std::unique_ptr<PowerSupply> psu;
    if (config.drive == DriveMode::Scpi) psu = std::make_unique<ScpiPowerSupply>(config.scpi);
    return std::make_unique<InstrumentRig>(config, std::move(daq), std::move(psu));
}

std::unique_ptr<LiveRig> makeReplayRig(const std::string& csvPath, double speed, double R0_ohm) {
    return std::make_unique<ReplayRig>(csvPath, speed, R0_ohm);
}

} // namespace sma::dev
