#pragma once
// A rig made of a DAQ and a supply (real or simulated), with the thesis signal
// conditioning and the rig file's safety limits in between.
//
// Safety paths do not depend on this object's thread (the GUI's): the conditioning, the
// limits, the temperature latch and the host-stall guard run in RigProcessor on the DAQ's
// thread, and a fatal fault of either device zeroes the other one directly, through a queued
// connection into that device's own I/O thread. Every stop path sets the heating output to
// 0 V before it stops the stream or closes a port.
#include <memory>

#include "devices/common/io_thread.h"
#include "devices/daq/daq_device.h"
#include "devices/psu/power_supply.h"
#include "devices/rig/live_rig.h"
#include "devices/rig/rig_config.h"
#include "devices/rig/rig_processor.h"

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

public slots:
    void start() override;
    void stop() override;
    void emergencyStop() override;
    void setDriveVoltage(double V) override;
    void playProgram(const Waveform& w, double wireR_ohm = NAN) override;
    void holdProgram(bool hold) override;
    void playControl(std::shared_ptr<ctrl::ClosedLoop> loop, double wireR_ohm = NAN) override;
    void reportFilterTemperature(double T_upper_C) override;
    void watchHostBeat(dev::HostBeat beat) override;

private:
    void setState(RigState s);
    void onDaqOpened(const DaqInfo& info);
    void onPsuOpened(const QString& identity);
    void onProcessed(const RigBlockPtr& block);
    void onDeviceFault(const DeviceFault& f);
    void zeroEverything();

    RigConfig config_;
    IoThread daqThread_;
    std::unique_ptr<IoThread> psuThread_; // SCPI supplies get their own thread
    DaqDevice* daq_ = nullptr;
    PowerSupply* psu_ = nullptr;
    RigProcessor* processor_ = nullptr;  // on the DAQ's thread
    RigState state_ = RigState::Idle;
    QString daqIdentity_, psuIdentity_;
    double startHost_s_ = 0.0;
};

} // namespace sma::dev
