#pragma once
// What the status bar and the devices panel show about a running session.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "app/session/nis_monitor.h"
#include "estimators/estimator.h"

namespace sma::app {

struct SessionStats {
    double deviceRate_Hz = 0.0;   // from the device's own sample times
    std::uint64_t samples = 0;    // received from the rig
    std::uint64_t filtered = 0;   // stepped by the filter
    std::uint64_t seqGaps = 0;    // samples lost between device and filter (sequence numbers)
    std::uint64_t framesMissed = 0, crcErrors = 0, malformed = 0; // the link's counters
    double us_per_step = 0.0;     // filter cost, smoothed
    double nisMean = NAN;
    NisHealth nis = NisHealth::Unknown;
    double requested_V = 0.0;     // what the session asked for
    double applied_V = 0.0;       // what the rig reports it commanded (V_cmd_V)
    double measuredVT_V = NAN;    // what it measured across wire + R0
    bool limited = false;         // the rig clamped the last set-point
    bool mismatch = false;        // applied or measured disagrees with the request for > 0.5 s
    double rigTemperature_C = NAN; // the interlock's estimate
    std::uint64_t rows = 0;       // written to the recording (approximate while running)
    // What the filter has learned about the wire so far: its parameter states at the last
    // estimate (selfsense: h and Cv scales, temperature shift, series resistance, stiffness
    // scale, P(stiffness off)), named by the estimator's parameterNames().
    std::vector<std::string> parameterNames;
    std::array<double, est::kMaxParams> parameters{};
    std::array<double, est::kMaxParams> parameterSds = est::noParamValues();  // their sds (NaN: none)
};

} // namespace sma::app
