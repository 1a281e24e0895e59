#pragma once
// The options of `smasense` (QCommandLineParser): what to connect, what to play, which
// filter, where to record, and the scripted-demo controls (--start, --screenshot,
// --screenshot-at, --quit-at-end) the tests and the README screenshots use.
#include <QString>
#include <QStringList>

#include <optional>
#include <string>
#include <vector>

class QCoreApplication;

namespace sma::gui {

struct CommandLine {
    QString rig;            // "simulated", a rig file, or a recording (.csv) to replay
    QString waveform;       // builtin or file
    QString filter;
    QString params;         // builtin or file
    QString system;         // spring | beam
    QString sessionDir;
    QString sessionFile;    // a saved session to restore
    QString daqPort, psuPort;
    QString analyze;        // a recording to open in offline analysis
    std::optional<double> speed;
    std::optional<double> q, r; // filter process noise and measurement variance (ohm^2)
    // The simulated wire against the filter's set (as smasense-cli run --wire-*); unset: the session's.
    std::optional<double> wireH, wireCv, wireDT, wireRs, wireK;
    // Closed-loop control (as smasense-cli run --control displacement --setpoint W --feedback F
    // --gains FILE); unset: the session's Control tab as it is.
    bool control = false;
    QString setpoint, feedback, gains;
    bool start = false;
    QString screenshot;     // FILE.png of the main window
    double screenshotAt_s = NAN; // run time; NaN: when the run ends (or at once without --start)
    QString screenshotView; // bring one view to the front: plots|phase|hysteresis|waveform|parameters|analysis
    bool screenshotCrop = false; // save only that view's dock, not the whole window
    bool quitAtEnd = false;
    double testThrowAt_s = NAN; // hidden --test-throw-at: a slot throws at this run time (tests only)
    bool dark = false;
    bool benchmark = false; // headless frame-time / latency benchmark (prints JSON, quits)
    double benchmarkRate_Hz = 1000.0;
    double benchmarkSeconds = 20.0;
};

// Parses app's arguments; on a bad value prints the error and returns nullopt (exit 2).
std::optional<CommandLine> parseCommandLine(const QCoreApplication& app);
// The same on an explicit argument list (the first is the program name); for tests.
std::optional<CommandLine> parseCommandLine(const QStringList& arguments);

// Qt's X11 session management takes "-session <id>" / "--session <id>" out of argv before any
// parser sees it, so our --session FILE would vanish silently: main() passes it on as
// --session=FILE.
std::vector<std::string> joinSessionOption(int argc, char** argv);

} // namespace sma::gui
