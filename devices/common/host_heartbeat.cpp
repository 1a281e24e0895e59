#include "devices/common/host_heartbeat.h"

#include "devices/common/host_clock.h"

namespace sma::dev {

HostHeartbeat::HostHeartbeat(QThread* thread, int period_ms)
    : beat_(std::make_shared<std::atomic<double>>(hostTime_s())), timer_(new QTimer) {
    timer_->moveToThread(thread);
    auto beat = beat_;
    QObject::connect(timer_, &QTimer::timeout, timer_, [beat] { beat->store(hostTime_s()); });
    QTimer* t = timer_;
    // A timer starts and stops in its own thread.
    QMetaObject::invokeMethod(t, [t, period_ms] { t->start(period_ms); }, Qt::QueuedConnection);
}

HostHeartbeat::~HostHeartbeat() {
    // Deleted in its thread (it stops there); a finished thread deletes it as it ends.
    timer_->deleteLater();
}

} // namespace sma::dev
