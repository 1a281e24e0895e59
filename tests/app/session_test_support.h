#pragma once
// Helpers of the session tests: settings for a fast simulated run and a way to wait for a
// signal without blocking the event loop.
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QString>

#include <functional>

#include "app/session/session_settings.h"
#include "waveform/waveform.h"

namespace sma::test {

// The simulated rig at x speed real time, a short waveform, recording into dir.
inline app::SessionSettings fastSimulatedRun(const QString& dir, double speed = 20.0, double duration_s = 12.0) {
    app::SessionSettings s = app::SessionSettings::defaults();
    s.rig.speed = speed;
    s.waveform = Waveform::pwl({{0, 0}, {3, 6}, {6, 6}, {9, 0}}, duration_s, 10.0);
    s.waveform.setName("test-pulse");
    s.sessionDir = dir.toStdString();
    return s;
}

// Runs the event loop until pred() or timeout; returns pred().
inline bool waitFor(const std::function<bool()>& pred, int timeout_ms = 60000) {
    QElapsedTimer t;
    t.start();
    while (!pred() && t.elapsed() < timeout_ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    return pred();
}

} // namespace sma::test
