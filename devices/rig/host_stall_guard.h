#pragma once
// Zeroes the heating when the host stops taking the rig's samples.
//
// InstrumentRig lives on the GUI thread, and so do its temperature latch and the session's
// waveform clock. A GUI that hangs would hold the last set-point with nothing watching the
// wire, while the firmware's host watchdog stays fed from the DAQ's I/O thread. This guard runs
// on the DAQ's thread: it sees every block the DAQ produces and every acknowledgement the rig
// sends back after handling one. When produced blocks wait unacknowledged, with no progress,
// for longer than limits.host_stall_s, it sets the DAQ output and the supply to 0 V itself,
// raises the shared latch that keeps every later set-point at 0 V until the next start, and
// reports a fatal fault (which the rig handles like any device fault once its thread runs
// again). A host that is alive but behind still acknowledges and never trips it.
#include <QObject>
#include <QString>
#include <QTimer>

#include <atomic>
#include <cstdint>
#include <memory>

#include "devices/common/device_fault.h"
#include "devices/daq/daq_device.h"
#include "devices/psu/power_supply.h"

namespace sma::dev {

class HostStallGuard : public QObject {
    Q_OBJECT
public:
    HostStallGuard(DaqDevice* daq, PowerSupply* psu, double timeout_s, QString rigName,
                   std::shared_ptr<std::atomic<bool>> tripped);

    // All on the DAQ's thread (queued from the rig's).
    void arm();     // streaming began: watch from now on
    void disarm();  // the rig stops: nothing to watch
    void acknowledged(std::uint64_t seq);

signals:
    void fault(sma::dev::DeviceFault fault);

private:
    void onBlock(const RawBlockPtr& block);
    void check();

    DaqDevice* daq_;
    PowerSupply* psu_;
    double timeout_s_;
    QString rigName_;
    std::shared_ptr<std::atomic<bool>> tripped_;
    QTimer timer_;
    bool armed_ = false;
    bool pending_ = false;       // blocks produced and not yet all acknowledged
    double pendingSince_s_ = 0;  // since then no acknowledgement made progress
    std::uint64_t lastProduced_ = 0;
    std::uint64_t lastAcked_ = 0;
};

} // namespace sma::dev
