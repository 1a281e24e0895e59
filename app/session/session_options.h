#pragma once
// The session options that both `smasense-cli run` (CLI11, through cli/arg_parser.h) and the
// GUI `smasense` (QCommandLineParser) take: what to connect, what to play, which filter with
// which noise, and the simulated wire's deviations from the filter's set. Declared here once;
// each front end builds its options from this table, so a name, a value name or a help line
// cannot differ between the two.
#include <string_view>

namespace sma::app {

struct SessionOption {
    const char* name;       // --name
    const char* valueName;  // the <value> in the help
    const char* help;       // lower case, no final period: the CLI's help line
    const char* cliDefault; // what `smasense-cli run` takes when it is not given; nullptr: none.
                            // The GUI has no defaults: an option it is not given keeps the session's.
    bool gui;               // the GUI takes it too
    const char* guiNote;    // appended to the GUI's help line (nullptr: nothing)
};

inline constexpr SessionOption kSessionOptions[] = {
    {"rig", "simulated|rig.json|rec.csv",
     "the rig: the simulated thesis rig, a rig file (or an installed one by name, e.g. thesis-arduino), or a "
     "recording to replay",
     "simulated", true, nullptr},
    {"waveform", "file|builtin", "heating waveform (its volts across the wire unless it says \"across\": \"wire+R0\")",
     "thesis-full", true, nullptr},
    {"filter", "name", "selfsense (recommended), ekf-implicit, ekf-explicit, ukf, ekf-varq, ekf-aug, openloop, onboard (the DAQ board's own EKF)",
     "selfsense", true, "with --analyze a comma-separated list"},
    {"params", "file|builtin", "the filter's parameter set", "thesis-table-3.1", true, nullptr},
    {"system", "spring|beam", "bias system", "spring", true, nullptr},
    {"q", "Q", "process noise, Q = q I", "1e-6", true, nullptr},
    {"r", "R", "measurement variance, ohm^2", "0.0025", true, nullptr},
    {"port", "PATH", "DAQ serial port (overrides the rig file; a pty is fine)", nullptr, true, nullptr},
    {"psu-port", "PATH", "SCPI supply serial port (overrides the rig file)", nullptr, true, nullptr},
    {"baud", "N", "DAQ baud rate (overrides the rig file)", nullptr, false, nullptr},
    {"speed", "N", "simulated rig: N x real time; replay: x0.1...x100", "1", true, nullptr},
    {"wire-h-scale", "X", "simulated rig: the wire's h is X times the set's", "1", true, nullptr},
    {"wire-cv-scale", "X", "simulated rig: the wire's Cv is X times the set's", "1", true, nullptr},
    {"wire-T-shift", "C", "simulated rig: the wire's As, Af, Ms, Mf are C °C above the set's", "0", true, nullptr},
    {"wire-r-series", "OHM", "simulated rig: extra series resistance of leads and contacts", "0", true, nullptr},
    {"wire-stiffness-scale", "X", "simulated rig: the bias stiffness (Ks or EI) is X times the set's", "1", true,
     nullptr},
    // Closed-loop displacement control (docs/control.md); in the GUI they fill its Control tab.
    {"control", "displacement", "closed-loop control of the displacement instead of playing --waveform", nullptr,
     true, "ticks the Control tab's box"},
    {"setpoint", "file|builtin", "with --control: the set-point profile in mm (setpoint-steps, setpoint-sine-0.05Hz, "
     "setpoint-staircase, a .json or a .csv of t_s, mm)", nullptr, true, nullptr},
    {"feedback", "name", "with --control: a filter's estimate (selfsense, ...), laser, or none (feed-forward only)",
     nullptr, true, nullptr},
    {"gains", "FILE", "with --control: the controller's gains file (smasense-cli calibrate control writes one)", nullptr,
     true, nullptr},
};

} // namespace sma::app
