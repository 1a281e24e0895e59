#pragma once
// The rig's per-sample work, on the DAQ's I/O thread: the thesis signal conditioning, the rig
// file's safety limits (voltage, current, the wire-temperature latch) and the host-stall guard.
//
// It runs where the samples arrive, so no safety decision waits for the GUI thread, which holds
// the session's waveform clock and draws the views. The host-stall guard: InstrumentRig
// acknowledges every conditioned block once its own thread has handled it. When blocks wait
// unacknowledged, with no progress, for longer than limits.host_stall_s, the application has
// stopped responding (the firmware's host watchdog cannot see that: this thread keeps feeding
// it), so the processor sets the DAQ output and the supply to 0 V itself, keeps every later
// set-point at 0 V until the next run, and reports a fatal HostStalled fault. A host that is
// alive but behind still acknowledges and never trips it. Under closed-loop control the session
// also hands over a beat from its own worker thread (watchHostBeat, host_heartbeat.h): the loop
// acts here, so a GUI thread that is late only delays the plots; the host then counts as lost
// when the beat has stopped for host_stall_s too, or the GUI has taken no block for
// kGuiStallFactor x host_stall_s (an operator who cannot stop the run for that long).
//
// The heating program (LiveRig::playProgram) runs here too: its time advances with the device
// clock of the samples while it is not held, and after each block the voltage for the time of
// its last sample is set (a zero-order hold at the block rate, as the DAQ takes one set-point
// per block), however busy the GUI thread is.
//
// Closed-loop displacement control (playControl, docs/control.md) is a program too: the loop
// (core/control/closed_loop.h) steps on every conditioned sample here, and after each block its
// voltage goes through the same path (wire -> wire + R0, the limits, hold, end, stop, E-STOP, the
// host-stall cut). Its health fallback is 0 V without the sensing floor.
//
// The sensing voltage (drive.sense_voltage_V, off by default) is a floor under the program's
// set-point while the program plays, so the wire carries enough current for R (4.2) while it
// cools. Safety first: it never applies when the run is not armed (stop, E-STOP and fatal faults
// end() it), after a host stall, under the temperature latch, while held, past the program's
// end, or to a manual set-point (request(): the session's stop sends 0 V that way); those are
// 0 V as before. The limits apply to it like to any set-point.
#include <QObject>
#include <QString>
#include <QTimer>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "control/closed_loop.h"
#include "devices/common/device_fault.h"
#include "devices/common/host_heartbeat.h"
#include "devices/common/sample_blocks.h"
#include "devices/daq/daq_device.h"
#include "devices/psu/power_supply.h"
#include "devices/rig/rig_config.h"
#include "devices/rig/safety_limiter.h"
#include "devices/rig/signal_conditioner.h"
#include "waveform/waveform.h"

namespace sma::dev {

class RigProcessor : public QObject {
    Q_OBJECT
public:
    // analog: psu is the analog drive through the DAQ output, on this thread; otherwise a
    // SCPI supply on its own thread.
    RigProcessor(const RigConfig& config, DaqDevice* daq, PowerSupply* psu, bool analog);

    // All on the DAQ's thread, queued from InstrumentRig in the order it calls them.
    void begin();                  // a new run: laser zero, thermal estimate and latches reset
    // Streaming began: set-points apply, and the host is watched unless watchHost is false (a
    // batch run in lock step: nothing else could stall it, and it has no event loop for timers).
    void arm(bool watchHost = true);
    void end();                    // the run stops: set-point 0, nothing watched
    void request(double V);        // the session's set-point across wire + R0; ends a program
    // The heating program, from time 0 at the next sample; wireR_ohm: LiveRig::playProgram.
    void play(const Waveform& w, double wireR_ohm = NAN);
    // Closed-loop control as the program (LiveRig::playControl): the loop's set-point gives the
    // program's time and end; its voltage across the wire replaces the waveform's.
    void playControl(std::shared_ptr<ctrl::ClosedLoop> loop, double wireR_ohm = NAN);
    void hold(bool hold);          // hold: 0 V and the program time stands; release: it goes on
    void acknowledged(std::uint64_t seq);
    // The host's beat from a thread other than the GUI's (null: none, the acknowledgements alone).
    void watchHostBeat(HostBeat beat);
    static constexpr double kGuiStallFactor = 4.0;
    // The running filter's T + 2σ (LiveRig::reportFilterTemperature): the interlock acts on the
    // higher of it and its own estimate.
    void filterTemperature(double T_upper_C);

signals:
    void processed(sma::dev::RigBlockPtr block);
    void limitApplied(double requested_V, double applied_V, QString reason);
    void fault(sma::dev::DeviceFault fault);
    void controlEvent(QString text);  // the control loop fell back to 0 V (and why)

private:
    void onRawBlock(const RawBlockPtr& block);
    void applyLimited(double requested_V, bool report);
    void setRequested(double V);
    bool sensing() const;               // the sensing floor applies now
    double target(double V) const;      // the set-point V with the floor, before the limits
    void setSupply(double V);
    void checkHost();
    bool updateTemperatureLatch();  // true when the latch changed (and the set-point with it)
    double programVoltage() const;  // the program's set-point across wire + R0 now
    void trackResistance(double R_meas_ohm);
    void stepControl(RigSample& s);      // one sample through the control loop
    double controlCeiling_V() const;     // the most the limits allow now, across the wire

    RigConfig config_;
    DaqDevice* daq_;
    PowerSupply* psu_;
    bool analog_;
    SignalConditioner conditioner_;
    SafetyLimiter limiter_;
    QTimer hostTimer_;
    bool armed_ = false;
    double requested_V_ = 0.0;  // what the session asked for
    double applied_V_ = 0.0;    // after the limits (and what the SCPI supply confirmed)
    bool tempLatched_ = false;
    bool stalled_ = false;      // the host stopped responding: 0 V until the next run
    bool sensingApplied_ = false; // the last applied set-point had the sensing floor
    bool haveT0_ = false;
    double t0_s_ = 0.0, lastT_s_ = 0.0;
    std::optional<Waveform> program_;
    std::shared_ptr<ctrl::ClosedLoop> control_;  // with program_ = its set-point: closed-loop control
    bool held_ = false;
    // The wire's R for delivering a program across the wire: the measured R smoothed over a few
    // samples (the ratio (R + R0)/R moves 1 % for a 1 Ω error at 20 Ω), held while it cannot be
    // measured (0 V).
    double wireR_ohm_ = NAN;
    std::string lastReason_;  // of the clamp in force (empty: none), so a lasting one is reported once
    double programT_s_ = 0.0;          // program time at the last sample
    double programLastSample_s_ = NAN; // rig time of the last sample the program counted
    // Blocks are pending while lastAcked_ < lastProduced_; pendingSince_s_ is when that began
    // or when an acknowledgement last made progress.
    double pendingSince_s_ = 0;
    std::uint64_t lastProduced_ = 0, lastAcked_ = 0;
    HostBeat beat_;  // under control: the session worker's beat
};

} // namespace sma::dev
