#pragma once
// Everything a run needs, as one value: the rig (simulated, a rig file, or the replay of a
// recording) with its port overrides and speed, the waveform, the filter and its settings,
// the parameter set the filter uses and the bias system, and where to record. The session
// JSON (session.json next to each recording, and File > Save session) is this value plus
// the GUI's view state; toJson/fromJson round-trip it exactly.
#include <string>
#include <vector>

#include "app/session/control_choice.h"
#include "estimators/estimator.h"
#include "json/json_value.h"
#include "model/material_params.h"
#include "model/wire_deviation.h"
#include "model/sma_model.h"
#include "waveform/waveform.h"

namespace sma::app {

struct RigChoice {
    enum class Kind { Simulated, RigFile, Replay };
    Kind kind = Kind::Simulated;
    std::string rigFile;      // Kind::RigFile: the rig JSON
    std::string replayFile;   // Kind::Replay: the recording played as a rig
    std::string daqPort;      // overrides the rig file's DAQ port (a pty is fine)
    std::string psuPort;      // overrides the rig file's SCPI supply port
    int daqBaud = 0;          // 0: the rig file's
    // --filter onboard: ask the Arduino for its on-board EKF (ekf-explicit) when the rig file asks none.
    bool onboardEstimate = false;
    double speed = 1.0;       // simulated: x real time; replay: x0.1...x100
    double rateHz = 0.0;      // sample rate; 0: the rig file's (100 Hz for the simulated rig)
    bool asFastAsPossible = false; // simulated only: no real-time pacing (tests, batch runs)
    // Simulated only: how the simulated wire differs from the filter's set (none: a matched plant).
    ModelAdjust plantDeviation;
    // A simulated DAQ only (the built-in rig or a rig file with daq.type "simulated"): record the plant's truth columns (T_true_C ... delta_true_mm) next to the
    // measured ones, so the recording can be scored (CLI --record-truth; the GUI always).
    bool recordTruth = false;
};

struct FilterChoice {
    std::string name = "selfsense";   // est::estimatorNames()
    est::EstimatorSettings settings;  // q, r (ohm^2), sigma-point regeneration
};

struct SessionSettings {
    RigChoice rig;
    Waveform waveform;
    FilterChoice filter;
    ControlChoice control;  // closed-loop displacement control instead of the waveform (issue 23)
    // The filter's parameter set. paramsSpec is where it came from (a builtin name or a
    // file); if params differs from what that spec loads, it was edited in the GUI.
    std::string paramsSpec = "thesis-table-3.1";
    MaterialParams params;
    SystemKind system = SystemKind::Spring;
    std::string sessionDir = "sessions";  // each run gets <sessionDir>/<date_time>/run.csv
    std::string outPath;                  // if set: the recording goes exactly here (CLI --out)

    // Defaults: the simulated rig, thesis-full, selfsense on thesis-table-3.1, spring.
    static SessionSettings defaults();
    // Everything that would make start() fail, each naming the field; empty when ready.
    std::vector<std::string> problems() const;
    bool paramsEdited() const;

    json::Value toJson() const;
    // Throws std::invalid_argument naming the field ("session.filter.q: must be a number").
    static SessionSettings fromJson(const json::Value& v);
};

const char* toString(RigChoice::Kind k);
RigChoice::Kind rigKindFromString(const std::string& s); // throws std::invalid_argument

} // namespace sma::app
