#pragma once
// A rig made of a DAQ and a supply (real or simulated), with the thesis signal
// conditioning and the rig file's safety limits in between.
//
// Safety paths do not depend on this object's thread: a fatal fault of either
// device zeroes the other one directly, through a queued connection into that
// device's own I/O thread. Every stop path sets the heating output to 0 V
// before it stops the stream or closes a port.
#include <atomic>
#include <memory>

#include "devices/common/io_thread.h"
#include "devices/daq/daq_device.h"
#include "devices/psu/power_supply.h"
#include "devices/rig/host_stall_guard.h"
#include "devices/rig/live_rig.h"
#include "devices/rig/rig_config.h"
#include "devices/rig/safety_limiter.h"
#include "devices/rig/signal_conditioner.h"

namespace sma::dev {

class InstrumentRig : public LiveRig {
    Q_OBJECT
public:
    // psu == nullptr: analog programming through the DAQ output (thesis 7.2).
    InstrumentRig(const RigConfig& config, std::unique_ptr<DaqDevice> daq, std::unique_ptr<PowerSupply> psu = {},
                  QObject* parent = nullptr);
    ~InstrumentRig() override;

    QString description() const override;
    RigState state() const override { return state_; }
    const RigConfig& config() const { return config_; }
    double temperatureEstimate_C() const { return limiter_.temperatureEstimate_C(); }

public slots:
    void start() override;
    void stop() override;
    void emergencyStop() override;
    void setDriveVoltage(double V) override;

private:
    void setState(RigState s);
    void onDaqOpened(const DaqInfo& info);
    void onPsuOpened(const QString& identity);
    void onRawBlock(const RawBlockPtr& block);
    void onDeviceFault(const DeviceFault& f);
    void zeroEverything();
    void applyLimited(double requested_V, bool report);

    RigConfig config_;
    IoThread daqThread_;
    std::unique_ptr<IoThread> psuThread_; // SCPI supplies get their own thread
    DaqDevice* daq_ = nullptr;
    PowerSupply* psu_ = nullptr;
    HostStallGuard* stallGuard_ = nullptr;  // on the DAQ's thread
    // Raised by the guard (DAQ thread) when it zeroed the heating: set-points stay 0 V until start().
    std::shared_ptr<std::atomic<bool>> stalled_ = std::make_shared<std::atomic<bool>>(false);
    bool analog_ = true;
    SignalConditioner conditioner_;
    SafetyLimiter limiter_;
    RigState state_ = RigState::Idle;
    QString daqIdentity_, psuIdentity_;
    double requested_V_ = 0.0;  // what the app asked for
    double applied_V_ = 0.0;    // after the limits (and what the SCPI supply confirmed)
    bool haveT0_ = false;
    double t0_s_ = 0.0;
    double lastT_s_ = 0.0;
    double startHost_s_ = 0.0;
    bool tempLatched_ = false;
};

} // namespace sma::dev
