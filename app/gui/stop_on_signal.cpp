#include "app/gui/stop_on_signal.h"

#include <QApplication>
#include <QTimer>

#include <cstdio>

#include "app/gui/main_window.h"

namespace sma::gui {

StopOnSignal::StopOnSignal(MainWindow* window) : QObject(window), window_(window) {
    connect(&signals_, &app::StopSignals::received, this, &StopOnSignal::onSignal);
    connect(window_->session(), &app::SessionController::finished, this, [this] {
        if (!exiting_) return;
        // The recording is closed (finished comes after recordingClosed): close and exit now,
        // before a scripted run's own end handler can set another status.
        closeAndExit();
    });
}

void StopOnSignal::closeAndExit() {
    // Closing the last window would quit() with status 0 (a posted event that can land after
    // exit(code) and overwrite it): the status is ours.
    QApplication::setQuitOnLastWindowClosed(false);
    window_->close();
    QApplication::exit(exitCode_);
}

void StopOnSignal::stopThenExit(int code) {
    exitCode_ = code;
    exiting_ = true;
    app::SessionController* s = window_->session();
    if (s->isActive()) return; // finished() closes and exits
    QTimer::singleShot(0, this, [this] { closeAndExit(); });
}

void StopOnSignal::onSignal(int sig, int count) {
    app::SessionController* s = window_->session();
    const char* what = app::StopSignals::name(sig);
    if (count == 1) {
        std::fprintf(stderr, "smasense: %s: stopping (output to 0 V first)\n", what);
        if (s->isActive()) {
            s->addEvent(QStringLiteral("stop requested by %1").arg(QString::fromLatin1(what)));
            s->stop();
        }
        stopThenExit(128 + sig);
    } else {
        std::fprintf(stderr, "smasense: %s again: emergency stop\n", what);
        s->emergencyStop();
    }
}

void StopOnSignal::onException(const std::string& what) {
    std::fprintf(stderr, "smasense: internal error: %s: emergency stop (output to 0 V)\n", what.c_str());
    app::SessionController* s = window_->session();
    if (s->isActive()) s->addEvent(QStringLiteral("internal error: %1").arg(QString::fromStdString(what)));
    s->emergencyStop();
    stopThenExit(3);
}

} // namespace sma::gui
