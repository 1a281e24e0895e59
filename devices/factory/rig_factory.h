#pragma once
// Builds the rig a rig file describes: an Arduino or simulated DAQ, with the
// supply in analog-programming or SCPI mode, or a recording replayed as a rig.
// The one folder that includes the concrete devices of every other (daq, psu, rig,
// simulated, replay): kept out of rig/ so that rig/ never includes simulated/ or replay/,
// which build on it.
#include <memory>
#include <string>

#include "devices/rig/instrument_rig.h"
#include "devices/rig/live_rig.h"
#include "devices/rig/rig_config.h"

namespace sma::dev {

// Throws std::runtime_error (e.g. a parameter set that cannot be loaded).
std::unique_ptr<InstrumentRig> makeRig(const RigConfig& config);
// A recorded CSV as a live rig at speed ×1…×100.
std::unique_ptr<LiveRig> makeReplayRig(const std::string& csvPath, double speed, double R0_ohm = 5.0);

} // namespace sma::dev
