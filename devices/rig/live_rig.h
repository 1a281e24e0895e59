#pragma once
// What the app drives: a rig that starts, streams conditioned samples (t, V_T,
// V_SMA, R, measured displacement), takes heating set-points and stops. The
// instrument rig (real or simulated devices) and the replay of a recording
// both implement it, so the app and the tests cannot tell them apart.
//
// A rig lives in the thread that made it (usually the GUI thread); its device
// I/O runs on its own threads. Every slot returns at once.
#include <QObject>
#include <QString>

#include <cmath>
#include <memory>

#include "devices/common/device_fault.h"
#include "devices/common/host_heartbeat.h"
#include "devices/common/sample_blocks.h"
#include "control/closed_loop.h"
#include "waveform/waveform.h"

namespace sma::dev {

enum class RigState { Idle, Starting, Running, Stopping, Faulted };

class LiveRig : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~LiveRig() override = default;
    virtual QString description() const = 0;
    virtual RigState state() const = 0;

public slots:
    virtual void start() = 0;
    virtual void stop() = 0;                  // heating output to 0 V first, then the stream stops
    virtual void emergencyStop() = 0;         // 0 V on every path at once; reported as a fault
    virtual void setDriveVoltage(double V) = 0; // across wire + R0, clamped to the rig file's limits
    // Plays V(t) on the device clock, in the rig's I/O thread, so a busy GUI neither stretches
    // nor holds it: the program time advances with the samples (each carries it), the voltage
    // is set after each device block, 0 V from the end on. setDriveVoltage ends the program.
    // A replayed recording plays none (its own time is the program).
    // A waveform across the wire (Waveform::Across::Wire) is delivered as V·(R + R0)/R with the
    // rig's latest measured R; wireR_ohm is the R to assume before the first measurement (the
    // parameter set's R at ambient; NaN: the rig's minWireResistance_ohm).
    virtual void playProgram(const Waveform& w, double wireR_ohm = NAN) { (void)w, (void)wireR_ohm; }
    virtual void holdProgram(bool hold) { (void)hold; } // hold: 0 V, the program time stands
    // Closed-loop displacement control (docs/control.md) instead of a voltage program: the loop
    // runs in the rig's I/O thread on every sample, where they arrive, and its voltage (across
    // the wire) is applied after each block exactly like a program's, under the same limits,
    // hold, stop and E-STOP. Its set-point's time is the program time. A rig that cannot run
    // one (a replay) reports it through limitApplied and stays at 0 V.
    virtual void playControl(std::shared_ptr<ctrl::ClosedLoop> loop, double wireR_ohm = NAN) {
        (void)loop, (void)wireR_ohm;
        emit limitApplied(0.0, 0.0, QStringLiteral("this rig cannot run closed-loop control: 0 V"));
    }
    // Under control: the host's beat from the session's worker thread, which the host-stall
    // guard counts as the host being alive while the GUI thread is late (rig_processor.h).
    // Until the next start. A replay has no guard and ignores it.
    virtual void watchHostBeat(dev::HostBeat beat) { (void)beat; }
    // The running filter's upper wire temperature (T + 2σ): the over-temperature interlock acts
    // on the higher of it and the rig's own estimate. A replay ignores it.
    virtual void reportFilterTemperature(double T_upper_C) { (void)T_upper_C; }

signals:
    void started(QString description);
    void stopped();
    void samples(sma::dev::RigBlockPtr block);
    void fault(sma::dev::DeviceFault fault);
    void limitApplied(double requested_V, double applied_V, QString reason);
    // Something the operator should know that is no fault, e.g. what a reader repaired in
    // the input (a replayed recording's cut-off last line); the session logs it as an event.
    void notice(QString text);
    void stateChanged(sma::dev::RigState state);
};

} // namespace sma::dev

Q_DECLARE_METATYPE(sma::dev::RigState)
