#include "devices/rig/instrument_rig.h"

#include <cmath>

#include "devices/common/host_clock.h"
#include "devices/psu/analog_programmed_supply.h"

namespace sma::dev {

InstrumentRig::InstrumentRig(const RigConfig& config, std::unique_ptr<DaqDevice> daq,
                             std::unique_ptr<PowerSupply> psu, QObject* parent)
    : LiveRig(parent), config_(config), daqThread_(QStringLiteral("daq-io")), conditioner_(config.conditioning),
      limiter_(config.limits, config.conditioning.R0_ohm) {
    qRegisterMetaType<RigState>();
    qRegisterMetaType<DaqInfo>();
    analog_ = !psu;
    DaqDevice* d = daq.get();
    if (analog_) psu = std::make_unique<AnalogProgrammedSupply>(d, config.analog);
    // Hosted objects are destroyed in the order they were hosted: the guard before the devices
    // it zeroes, the analog supply before the DAQ it drives.
    stallGuard_ = daqThread_.host(std::make_unique<HostStallGuard>(d, psu.get(), config.limits.hostStall_s,
                                                                   QString::fromStdString(config.name), stalled_));
    connect(stallGuard_, &HostStallGuard::fault, this, &InstrumentRig::onDeviceFault);
    if (analog_) {
        psu_ = daqThread_.host(std::move(psu));
    } else {
        psuThread_ = std::make_unique<IoThread>(QStringLiteral("psu-io"));
        psu_ = psuThread_->host(std::move(psu));
    }
    daq_ = daqThread_.host(std::move(daq));

    connect(daq_, &DaqDevice::opened, this, &InstrumentRig::onDaqOpened);
    connect(daq_, &DaqDevice::samplesReady, this, &InstrumentRig::onRawBlock);
    connect(daq_, &DaqDevice::fault, this, &InstrumentRig::onDeviceFault);
    connect(psu_, &PowerSupply::opened, this, &InstrumentRig::onPsuOpened);
    connect(psu_, &PowerSupply::fault, this, &InstrumentRig::onDeviceFault);
    connect(daq_, &DaqDevice::streamingStarted, this, [this](double) {
        if (state_ != RigState::Starting) return;
        HostStallGuard* g = stallGuard_;
        post(g, [g] { g->arm(); });
        setState(RigState::Running);
        emit started(description());
    });
    connect(psu_, &PowerSupply::voltageApplied, this, [this](double V) {
        if (!analog_) applied_V_ = V; // the SCPI supply confirmed it
    });
    // Direct safety interlocks, in the devices' own threads.
    PowerSupply* p = psu_;
    DaqDevice* q = daq_;
    connect(daq_, &DaqDevice::fault, psu_, [p](const DeviceFault& f) {
        if (f.fatal) p->zeroOutput();
    });
    connect(psu_, &PowerSupply::fault, daq_, [q](const DeviceFault& f) {
        if (f.fatal) q->setOutput(0.0);
    });
}

InstrumentRig::~InstrumentRig() {
    // The guard must not act on a supply whose thread is already gone (psuThread_ goes first).
    HostStallGuard* g = stallGuard_;
    QMetaObject::invokeMethod(g, [g] { g->disarm(); }, Qt::BlockingQueuedConnection);
    // The device destructors close their ports with the output at 0 (IoThread
    // deletes them in their threads); make the intent explicit first.
    zeroEverything();
}

QString InstrumentRig::description() const {
    QString s = QString::fromStdString(config_.name);
    if (!daqIdentity_.isEmpty()) s += QStringLiteral(": DAQ %1").arg(daqIdentity_);
    if (!psuIdentity_.isEmpty()) s += QStringLiteral(", supply %1").arg(psuIdentity_);
    return s;
}

void InstrumentRig::setState(RigState s) {
    if (s == state_) return;
    state_ = s;
    emit stateChanged(s);
}

void InstrumentRig::start() {
    if (state_ == RigState::Starting || state_ == RigState::Running) return;
    conditioner_.restartLaserZero();
    limiter_.reset();
    haveT0_ = false;
    tempLatched_ = false;
    stalled_->store(false);
    requested_V_ = applied_V_ = 0.0;
    startHost_s_ = hostTime_s();
    setState(RigState::Starting);
    DaqDevice* d = daq_;
    post(d, [d] { d->open(); });
}

void InstrumentRig::onDaqOpened(const DaqInfo& info) {
    daqIdentity_ = QStringLiteral("%1 on %2").arg(info.identity, info.port);
    if (state_ != RigState::Starting) return;
    PowerSupply* p = psu_;
    post(p, [p] { p->open(); });
}

void InstrumentRig::onPsuOpened(const QString& identity) {
    psuIdentity_ = identity;
    if (state_ != RigState::Starting) return;
    PowerSupply* p = psu_;
    DaqDevice* d = daq_;
    const double rate = config_.rateHz;
    post(p, [p] {
        p->setVoltage(0.0);
        p->setOutputEnabled(true);
    });
    post(d, [d, rate] { d->startStreaming(rate); });
}

void InstrumentRig::zeroEverything() {
    PowerSupply* p = psu_;
    DaqDevice* d = daq_;
    requested_V_ = applied_V_ = 0.0;
    post(p, [p] { p->zeroOutput(); });
    post(d, [d] { d->setOutput(0.0); });
}

void InstrumentRig::stop() {
    if (state_ == RigState::Idle) return;
    setState(RigState::Stopping);
    zeroEverything(); // first
    HostStallGuard* g = stallGuard_;
    post(g, [g] { g->disarm(); });
    PowerSupply* p = psu_;
    DaqDevice* d = daq_;
    post(p, [p] { p->close(); });
    post(d, [d] { d->close(); });
    setState(RigState::Idle);
    emit stopped();
}

void InstrumentRig::emergencyStop() {
    zeroEverything();
    DeviceFault f;
    f.device = QStringLiteral("Rig");
    f.port = QString::fromStdString(config_.name);
    f.kind = FaultKind::LimitExceeded;
    f.message = QStringLiteral("emergency stop: heating output set to 0 V");
    f.t_s = hostTime_s() - startHost_s_;
    emit fault(f);
    stop();
}

void InstrumentRig::applyLimited(double requested_V, bool report) {
    LimitDecision d = limiter_.limit(requested_V);
    if (stalled_->load()) {
        // The stall guard zeroed the heating while this thread was not running; what the
        // session still sends from before that is not applied.
        d.V_V = 0.0;
        d.clamped = requested_V != 0.0;
        d.reason = "the heating was cut after the application stopped responding";
    }
    if (d.clamped && report) emit limitApplied(requested_V, d.V_V, QString::fromStdString(d.reason));
    if (!analog_ || d.V_V != applied_V_) {
        applied_V_ = d.V_V;
        PowerSupply* p = psu_;
        const double v = d.V_V;
        post(p, [p, v] { p->setVoltage(v); });
    }
}

void InstrumentRig::setDriveVoltage(double V) {
    if (state_ != RigState::Running) {
        if (V != 0.0) emit limitApplied(V, 0.0, QStringLiteral("the rig is not running: 0 V"));
        return;
    }
    requested_V_ = V;
    applyLimited(V, true);
}

void InstrumentRig::onRawBlock(const RawBlockPtr& block) {
    if (!block || block->samples.empty()) return;
    auto out = std::make_shared<RigSampleBlock>();
    out->samples.reserve(block->samples.size());
    out->link = block->link;
    const double scale = config_.analog.gain * config_.analog.fullScale_V;
    for (const RawSample& raw : block->samples) {
        RigSample s = conditioner_.condition(raw);
        if (!haveT0_) {
            haveT0_ = true;
            t0_s_ = raw.t_s;
            lastT_s_ = raw.t_s;
        }
        s.t_s = raw.t_s - t0_s_;
        // What was commanded at this sample: the DAQ reports the output it applied.
        s.V_cmd_V = analog_ ? raw.outputFraction * scale : applied_V_;
        limiter_.observe(raw.t_s - lastT_s_, s.V_T_V, s.V_sma_V, s.R_meas_ohm);
        lastT_s_ = raw.t_s;
        s.T_est_C = limiter_.temperatureEstimate_C();
        out->samples.push_back(s);
    }
    // The temperature latch and the current limit move with the measurements.
    if (limiter_.overTemperature() && !tempLatched_) {
        tempLatched_ = true;
        applyLimited(requested_V_, true);
    } else if (tempLatched_ && !limiter_.overTemperature()) {
        tempLatched_ = false;
        applyLimited(requested_V_, false);
    } else if (requested_V_ > 0 && state_ == RigState::Running) {
        const LimitDecision d = limiter_.limit(requested_V_);
        if (std::abs(d.V_V - applied_V_) > 1e-9 && d.V_V < applied_V_) applyLimited(requested_V_, true);
    }
    DaqDevice* d = daq_;
    HostStallGuard* g = stallGuard_;
    const std::uint64_t last = block->samples.back().seq;
    post(d, [d, last] { d->acknowledge(last); });
    post(g, [g, last] { g->acknowledged(last); });
    emit samples(out);
}

void InstrumentRig::onDeviceFault(const DeviceFault& f) {
    DeviceFault g = f;
    g.t_s = f.t_s - startHost_s_;
    emit fault(g);
    if (!f.fatal || state_ == RigState::Idle) return;
    zeroEverything();
    if (state_ != RigState::Faulted) {
        setState(RigState::Faulted);
        PowerSupply* p = psu_;
        DaqDevice* d = daq_;
        post(d, [d] { d->stopStreaming(); });
        (void)p;
    }
}

} // namespace sma::dev
