#pragma once
// A liveness beat of the host from a thread other than the GUI's (issue 23, docs/control.md,
// "Where the loop runs"): a timer in that thread's event loop stores the host clock
// (hostTime_s) into a shared atomic every period. Under closed-loop control the rig's host-stall
// guard (RigProcessor) reads it: the loop acts on the rig's I/O thread, so a GUI thread that is
// busy for half a second (a screenshot at x8) only delays the plots, while a host whose other
// threads have stopped too is lost. The beat is read from any thread; nothing else is shared.
#include <QThread>
#include <QTimer>

#include <atomic>
#include <memory>

namespace sma::dev {

using HostBeat = std::shared_ptr<const std::atomic<double>>;

class HostHeartbeat {
public:
    // Beats in thread's event loop (which must be running) from now on, every period_ms.
    explicit HostHeartbeat(QThread* thread, int period_ms = 50);
    ~HostHeartbeat();  // stops the beat (its timer is deleted in its own thread)
    HostHeartbeat(const HostHeartbeat&) = delete;
    HostHeartbeat& operator=(const HostHeartbeat&) = delete;

    HostBeat beat() const { return beat_; }

private:
    std::shared_ptr<std::atomic<double>> beat_;
    QTimer* timer_;  // lives in the beating thread
};

} // namespace sma::dev
