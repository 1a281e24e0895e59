#pragma once
// What the command line asks the window to do by itself: apply --rig/--waveform/--filter/
// --params/--system/--session-dir/--speed and --control (after --session), --start the run, take the
// --screenshot at --screenshot-at seconds of run time (or when the run ends), run an
// --analyze, and --quit-at-end once the recording is closed. Exit code: 0, or 1 when the
// options could not be applied or the run did not start, 3 when the run ended in a fault.
#include <QObject>

#include "app/gui/command_line.h"
#include "app/session/control_choice.h"

namespace sma::gui {

class MainWindow;

class ScriptedRun : public QObject {
    Q_OBJECT
public:
    ScriptedRun(MainWindow* window, const CommandLine& options);
    // Applies the options; false (and a message on stderr) when one cannot be used.
    bool apply();
    void begin(); // after the window is shown

private:
    void applyControl(app::ControlChoice& c) const;  // throws std::runtime_error naming the option
    void takeScreenshot();
    void finish(int code);
    MainWindow* window_;
    CommandLine options_;
    bool shotTaken_ = false;
    bool ended_ = false;
    bool started_ = false; // the session reached Running (for the exit message)
    int exitCode_ = 0;
};

} // namespace sma::gui
