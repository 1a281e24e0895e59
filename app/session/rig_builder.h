#pragma once
// Makes the LiveRig a RigChoice describes: the simulated thesis rig (devices' default,
// paced at x speed or as fast as possible), a rig file (Arduino DAQ and analog or SCPI
// supply, with the operator's port overrides), or the replay of a recording.
#include <QString>

#include <memory>

#include "app/session/session_settings.h"
#include "devices/rig/live_rig.h"

namespace sma::app {

struct BuiltRig {
    std::unique_ptr<dev::LiveRig> rig;
    bool replay = false;
    double maxVoltage_V = NAN;   // the rig file's limit (NaN for a replay)
    std::string configName;      // rig file name / "simulated" / the recording
    json::Value configJson;      // the rig file as read (for the session JSON), or null
};

// Throws std::runtime_error (or dev::RigConfigError) naming the file and field.
BuiltRig buildRig(const RigChoice& choice);

} // namespace sma::app
