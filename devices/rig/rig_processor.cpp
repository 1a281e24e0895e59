#include "devices/rig/rig_processor.h"

#include <algorithm>
#include <cmath>

#include "devices/common/host_clock.h"
#include "devices/common/io_thread.h"

namespace sma::dev {

RigProcessor::RigProcessor(const RigConfig& config, DaqDevice* daq, PowerSupply* psu, bool analog)
    : config_(config), daq_(daq), psu_(psu), analog_(analog),
      conditioner_(config.conditioning), limiter_(config.limits, config.conditioning.R0_ohm), hostTimer_(this) {
    // Same thread as the DAQ: a direct call per produced block.
    connect(daq_, &DaqDevice::samplesReady, this, &RigProcessor::onRawBlock);
    connect(psu_, &PowerSupply::voltageApplied, this, [this](double V) {
        if (!analog_) applied_V_ = V;  // the SCPI supply confirmed it
    });
    // A tenth of the timeout, at most 100 ms: the cut comes at most 10 % late.
    hostTimer_.setInterval(std::clamp(int(config_.limits.hostStall_s * 100.0), 5, 100));
    connect(&hostTimer_, &QTimer::timeout, this, &RigProcessor::checkHost);
}

void RigProcessor::begin() {
    conditioner_.restartLaserZero();
    limiter_.reset();
    haveT0_ = false;
    tempLatched_ = false;
    stalled_ = false;
    sensingApplied_ = false;
    program_.reset();
    control_.reset();
    beat_.reset();
    wireR_ohm_ = NAN;  // a new run may be a new wire
    requested_V_ = applied_V_ = 0.0;
}

void RigProcessor::arm(bool watchHost) {
    armed_ = true;
    lastProduced_ = lastAcked_ = 0;
    if (watchHost) hostTimer_.start();
}

void RigProcessor::end() {
    program_.reset();
    control_.reset();
    beat_.reset();
    armed_ = false;
    sensingApplied_ = false;
    hostTimer_.stop();
    requested_V_ = applied_V_ = 0.0;
}

void RigProcessor::setSupply(double V) {
    PowerSupply* p = psu_;
    if (analog_) p->setVoltage(V);  // the analog drive is the DAQ output, on this thread
    else post(p, [p, V] { p->setVoltage(V); });     // the SCPI supply, on its own thread
}

bool RigProcessor::sensing() const {
    return config_.senseVoltage_V > 0.0 && armed_ && !stalled_ && !tempLatched_ && !limiter_.overTemperature() &&
           program_ && !held_ && programT_s_ < program_->duration_s() && !(control_ && control_->fallenBack());
}

double RigProcessor::target(double V) const { return sensing() ? std::max(V, config_.senseVoltage_V) : V; }

void RigProcessor::applyLimited(double requested_V, bool report) {
    sensingApplied_ = sensing();
    requested_V = target(requested_V);
    LimitDecision d = limiter_.limit(requested_V);
    if (stalled_) {
        // The host stopped responding and the heating was cut: set-points it still sends from
        // before that (its queue) are not applied.
        d.V_V = 0.0;
        d.clamped = requested_V != 0.0;
        d.reason = "the heating was cut after the application stopped responding";
    }
    if (d.clamped && report) emit limitApplied(requested_V, d.V_V, QString::fromStdString(d.reason));
    lastReason_ = d.clamped ? d.reason : std::string();
    if (!analog_ || d.V_V != applied_V_) {
        applied_V_ = d.V_V;
        setSupply(d.V_V);
    }
}

void RigProcessor::setRequested(double V) {
    requested_V_ = V;
    applyLimited(V, true);
}

void RigProcessor::request(double V) {
    if (!armed_) return;  // stopped meanwhile: the stop's 0 V stands
    program_.reset();
    control_.reset();
    setRequested(V);
}

void RigProcessor::play(const Waveform& w, double wireR_ohm) {
    if (!armed_) return;
    control_.reset();
    program_ = w;
    held_ = false;
    programT_s_ = 0.0;
    programLastSample_s_ = NAN;  // the next sample is program time 0
    if (std::isfinite(wireR_ohm) && wireR_ohm > 0) wireR_ohm_ = wireR_ohm;
    else if (!(wireR_ohm_ > 0)) wireR_ohm_ = config_.limits.minWireResistance_ohm;
    setRequested(programVoltage());
}

void RigProcessor::playControl(std::shared_ptr<ctrl::ClosedLoop> loop, double wireR_ohm) {
    if (!armed_ || !loop) return;
    loop->reset();  // from the loop's last(): 0 V until its first sample
    control_ = std::move(loop);
    program_ = control_->setpoint();  // the program's time, hold and end
    held_ = false;
    programT_s_ = 0.0;
    programLastSample_s_ = NAN;
    if (std::isfinite(wireR_ohm) && wireR_ohm > 0) wireR_ohm_ = wireR_ohm;
    else if (!(wireR_ohm_ > 0)) wireR_ohm_ = config_.limits.minWireResistance_ohm;
    setRequested(programVoltage());
}

double RigProcessor::controlCeiling_V() const {
    const double R = wireR_ohm_ > 0 ? wireR_ohm_ : config_.limits.minWireResistance_ohm;
    return limiter_.limit(config_.limits.maxVoltage_V).V_V * R / (R + config_.conditioning.R0_ohm);
}

void RigProcessor::stepControl(RigSample& s) {
    ctrl::ControlInput in;
    in.t_s = s.t_s;
    in.V_sma_V = s.V_sma_V;
    in.R_meas_ohm = s.R_meas_ohm;
    in.R_var_ohm2 = s.R_var_ohm2;
    in.delta_meas_mm = s.delta_meas_mm;
    const ctrl::ControlOutput& out = control_->step(in, programT_s_, controlCeiling_V(), held_ || stalled_);
    s.delta_ref_mm = out.delta_ref_mm;
    s.u_ctrl_V = out.u_V;
    s.ctrl_mode = double(int(out.mode));
    if (const std::string e = control_->takeEvent(); !e.empty()) emit controlEvent(QString::fromStdString(e));
}

double RigProcessor::programVoltage() const {
    // Under control the loop's last voltage (0 V from the set-point's end on, held, fallen back).
    const double V = control_ ? control_->last().u_V : program_->voltage(programT_s_);  // 0 V from the program's end on
    if (program_->across() == Waveform::Across::WireR0 || V <= 0.0) return V;
    // V across the wire: the supply drives wire + R0 in series (4.2), so it must give
    // V (R + R0) / R. The limiter clamps the result like any other set-point.
    const double R = wireR_ohm_ > 0 ? wireR_ohm_ : config_.limits.minWireResistance_ohm;
    return V * (R + config_.conditioning.R0_ohm) / R;
}

void RigProcessor::trackResistance(double R_meas_ohm) {
    if (!std::isfinite(R_meas_ohm) || R_meas_ohm <= 0) return;
    constexpr double kWeight = 0.2;  // ~5 samples: 50 ms at 100 Hz, a third of the noise sd
    wireR_ohm_ = wireR_ohm_ > 0 ? wireR_ohm_ + kWeight * (R_meas_ohm - wireR_ohm_) : R_meas_ohm;
}

void RigProcessor::hold(bool hold) {
    if (!armed_ || !program_ || hold == held_) return;
    held_ = hold;
    programLastSample_s_ = NAN;  // a held stretch does not count
    setRequested(hold ? 0.0 : programVoltage());
}

void RigProcessor::onRawBlock(const RawBlockPtr& block) {
    if (!block || block->samples.empty()) return;
    auto out = std::make_shared<RigSampleBlock>();
    out->samples.reserve(block->samples.size());
    out->link = block->link;
    const double scale = config_.analog.gain * config_.analog.fullScale_V;
    for (const RawSample& raw : block->samples) {
        RigSample s = conditioner_.condition(raw);
        s.onboard = raw.onboard;  // the board's own estimate (NaN: none)
        s.truth = raw.truth;  // the simulated plant's state, carried for scoring (unknown on hardware)
        if (!haveT0_) {
            haveT0_ = true;
            t0_s_ = raw.t_s;
            lastT_s_ = raw.t_s;
        }
        s.t_s = raw.t_s - t0_s_;
        // What was commanded at this sample: the DAQ reports the output it applied.
        s.V_cmd_V = analog_ ? raw.outputFraction * scale : applied_V_;
        limiter_.observe(raw.t_s - lastT_s_, s.V_T_V, s.V_sma_V, s.R_meas_ohm);
        trackResistance(s.R_meas_ohm);
        lastT_s_ = raw.t_s;
        s.T_est_C = limiter_.temperatureEstimate_C();
        if (program_) {
            if (!held_ && std::isfinite(programLastSample_s_)) programT_s_ += s.t_s - programLastSample_s_;
            programLastSample_s_ = held_ ? NAN : s.t_s;
            s.program_t_s = programT_s_;
            if (control_ && armed_) stepControl(s);
        }
        out->samples.push_back(s);
    }
    // The temperature latch and the current limit move with the measurements.
    // The next decision is a block from now.
    limiter_.setHorizon(block->samples.back().t_s - block->samples.front().t_s + 1.0 / std::max(1.0, config_.rateHz));
    if (!updateTemperatureLatch() && target(requested_V_) > 0 && armed_) {
        // The current and temperature limits move with the measurements, both ways: reported
        // when a clamp begins (or its reason changes), followed quietly while it lasts.
        const LimitDecision d = limiter_.limit(target(requested_V_));
        if (std::abs(d.V_V - applied_V_) > 1e-6) {
            const bool report = d.clamped && d.reason != lastReason_;
            applyLimited(requested_V_, report);
        }
    }
    if (program_ && !held_ && armed_) {
        const double V = programVoltage();
        if (V != requested_V_) setRequested(V);
    }
    // The sensing floor comes and goes with the program (its end, a hold, the latch): the
    // set-point follows even when the program's own voltage did not change (0 V -> 0 V at its end).
    if (sensing() != sensingApplied_) applyLimited(requested_V_, false);
    if (armed_) {
        if (lastAcked_ >= lastProduced_) pendingSince_s_ = hostTime_s();  // nothing was pending
        lastProduced_ = block->samples.back().seq;
    }
    emit processed(out);
}

bool RigProcessor::updateTemperatureLatch() {
    if (limiter_.overTemperature() && !tempLatched_) {
        tempLatched_ = true;
        applyLimited(requested_V_, true);  // reported: the session records the cut as an event
        return true;
    }
    if (tempLatched_ && !limiter_.overTemperature()) {
        tempLatched_ = false;
        applyLimited(requested_V_, false);
        return true;
    }
    return false;
}

void RigProcessor::filterTemperature(double T_upper_C) {
    limiter_.setFilterUpperBound(T_upper_C);
    if (armed_) updateTemperatureLatch();
}

void RigProcessor::acknowledged(std::uint64_t seq) {
    if (!armed_ || seq <= lastAcked_) return;
    lastAcked_ = seq;
    pendingSince_s_ = hostTime_s();  // progress: the host is taking blocks
}

void RigProcessor::watchHostBeat(HostBeat beat) { beat_ = std::move(beat); }

void RigProcessor::checkHost() {
    if (!armed_ || lastAcked_ >= lastProduced_ || stalled_) return;
    const double now = hostTime_s(), limit = config_.limits.hostStall_s;
    const double waited = now - pendingSince_s_;
    if (waited <= limit) return;
    if (beat_) {
        // The GUI is late; the host is lost only when its worker stopped beating as well, or the
        // GUI has been away for kGuiStallFactor x the limit.
        const double sinceBeat = now - beat_->load();
        if (sinceBeat <= limit && waited <= kGuiStallFactor * limit) return;
    }
    stalled_ = true;
    applied_V_ = 0.0;
    daq_->setOutput(0.0);
    PowerSupply* p = psu_;
    if (analog_) p->zeroOutput();
    else post(p, [p] { p->zeroOutput(); });
    DeviceFault f;
    f.device = QStringLiteral("Rig");
    f.port = QString::fromStdString(config_.name);
    f.kind = FaultKind::HostStalled;
    f.message = QStringLiteral("the application took no samples for %1 s (not responding): heating output "
                               "set to 0 V")
                    .arg(waited, 0, 'f', 2);
    f.t_s = hostTime_s();
    f.fatal = true;
    emit fault(f);
}

} // namespace sma::dev
