#include "devices/rig/host_stall_guard.h"

#include <algorithm>

#include "devices/common/host_clock.h"
#include "devices/common/io_thread.h"

namespace sma::dev {

HostStallGuard::HostStallGuard(DaqDevice* daq, PowerSupply* psu, double timeout_s, QString rigName,
                               std::shared_ptr<std::atomic<bool>> tripped)
    : daq_(daq), psu_(psu), timeout_s_(timeout_s), rigName_(std::move(rigName)), tripped_(std::move(tripped)),
      timer_(this) {
    // Same thread as the DAQ: a direct call per produced block.
    connect(daq_, &DaqDevice::samplesReady, this, &HostStallGuard::onBlock);
    // A tenth of the timeout, at most 100 ms: the trip comes at most 10 % late.
    timer_.setInterval(std::max(5, std::min(100, int(timeout_s_ * 100.0))));
    connect(&timer_, &QTimer::timeout, this, &HostStallGuard::check);
}

void HostStallGuard::arm() {
    armed_ = true;
    pending_ = false;
    lastProduced_ = lastAcked_ = 0;
    timer_.start();
}

void HostStallGuard::disarm() {
    armed_ = false;
    pending_ = false;
    timer_.stop();
}

void HostStallGuard::onBlock(const RawBlockPtr& block) {
    if (!armed_ || !block || block->samples.empty()) return;
    lastProduced_ = block->samples.back().seq;
    if (!pending_ && lastProduced_ > lastAcked_) {
        pending_ = true;
        pendingSince_s_ = hostTime_s();
    }
}

void HostStallGuard::acknowledged(std::uint64_t seq) {
    if (!armed_ || seq <= lastAcked_) return;
    lastAcked_ = seq;
    pending_ = lastAcked_ < lastProduced_;
    pendingSince_s_ = hostTime_s();  // progress: the host is taking blocks
}

void HostStallGuard::check() {
    if (!armed_ || !pending_) return;
    const double waited = hostTime_s() - pendingSince_s_;
    if (waited <= timeout_s_) return;
    // From here on every set-point the rig still sends is 0 V, then zero both paths now.
    tripped_->store(true);
    daq_->setOutput(0.0);
    PowerSupply* p = psu_;
    post(p, [p] { p->zeroOutput(); });
    disarm();
    DeviceFault f;
    f.device = QStringLiteral("Rig");
    f.port = rigName_;
    f.kind = FaultKind::HostStalled;
    f.message = QStringLiteral("the host took no samples for %1 s (application not responding): heating output "
                               "set to 0 V")
                    .arg(waited, 0, 'f', 2);
    f.t_s = hostTime_s();
    f.fatal = true;
    emit fault(f);
}

} // namespace sma::dev
