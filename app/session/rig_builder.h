#pragma once
// Makes the LiveRig a RigChoice describes: the simulated thesis rig (devices' default,
// paced at x speed or as fast as possible), a rig file (Arduino DAQ and analog or SCPI
// supply, with the operator's port overrides), or the replay of a recording.
#include <QString>

#include <memory>
#include <optional>
#include <string>

#include "app/session/session_settings.h"
#include "devices/rig/live_rig.h"

namespace sma::app {

struct BuiltRig {
    std::unique_ptr<dev::LiveRig> rig;
    bool replay = false;
    double maxVoltage_V = NAN;   // the rig file's limit (NaN for a replay)
    double senseVoltage_V = 0;   // the rig's sensing floor under a playing program (0: none)
    double R0_ohm = NAN;             // the divider's reference resistor (NaN for a replay)
    double maxCurrent_A = NAN;       // the rig file's limits, for the control loop's range
    double maxWireTemperature_C = NAN;
    bool simulated = false;      // the DAQ is the in-process simulation (it knows the plant's truth)
    bool replayTruth = false;    // a replayed simulation whose recording has the truth columns (kept in the new one)
    std::string configName;      // rig file name / "simulated" / the recording
    json::Value configJson;      // the rig file as read (for the session JSON), or null
};

// The wire the built-in simulated rig simulates: by default the session's own bias system and
// parameter set, edited or not (a matched plant), moved by RigChoice::plantDeviation when the
// operator wants a wire that is not the model. A rig file's "simulation" section always wins.
struct SimulatedPlant {
    std::optional<MaterialParams> params;   // the set itself; none: the rig's default set
    std::optional<SystemKind> system;
};

// Whether the recording's column header has every truth column of a simulation (reads the
// header only; false if the file cannot be read: the replay rig then reports why).
bool recordingHasTruth(const std::string& path);

// Throws std::runtime_error (or dev::RigConfigError) naming the file and field.
BuiltRig buildRig(const RigChoice& choice, const SimulatedPlant& plant = {});

} // namespace sma::app
