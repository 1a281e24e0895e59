#pragma once
// How the GUI ends when it is not the operator who closes it: a stop signal (SIGINT, SIGTERM,
// SIGHUP; app/session/stop_signals.h) or an exception that reached the event loop
// (GuardedApplication). Either way the run stops with the heating output at 0 V first and the
// recording closed with its stop event and 0 V row; then the window closes and the program
// exits: 128 + the signal number after a signal (the shell convention, as smasense-cli run),
// 3 after an exception. A second signal during the stop is an emergency stop.
#include <QObject>

#include <string>

#include "app/session/stop_signals.h"

namespace sma::gui {

class MainWindow;

class StopOnSignal : public QObject {
    Q_OBJECT
public:
    explicit StopOnSignal(MainWindow* window);
    bool install() { return signals_.install(); }
    // From GuardedApplication::onException.
    void onException(const std::string& what);

private:
    void onSignal(int sig, int count);
    void stopThenExit(int code);
    void closeAndExit();
    MainWindow* window_;
    app::StopSignals signals_;
    int exitCode_ = 0;
    bool exiting_ = false;
};

} // namespace sma::gui
