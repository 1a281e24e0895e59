#pragma once
// Runs the event loop until a condition holds or a timeout passes. Deferred
// deletes are processed too, as in a real QCoreApplication::exec() loop.
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QThread>

namespace sma::dev::test {

template <class Pred>
bool waitUntil(Pred pred, int timeout_ms) {
    QElapsedTimer t;
    t.start();
    while (!pred()) {
        if (t.elapsed() > timeout_ms) return false;
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        QThread::msleep(1);
    }
    return true;
}

inline void spin(int ms) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
        QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
        QThread::msleep(1);
    }
}

} // namespace sma::dev::test
