#include "devices/rig/instrument_rig.h"

#include "devices/common/host_clock.h"
#include "devices/psu/analog_programmed_supply.h"

namespace sma::dev {

InstrumentRig::InstrumentRig(const RigConfig& config, std::unique_ptr<DaqDevice> daq,
                             std::unique_ptr<PowerSupply> psu, QObject* parent)
    : LiveRig(parent), config_(config), daqThread_(QStringLiteral("daq-io")) {
    qRegisterMetaType<RigState>();
    qRegisterMetaType<DaqInfo>();
    const bool analog = !psu;
    DaqDevice* d = daq.get();
    if (analog) psu = std::make_unique<AnalogProgrammedSupply>(d, config.analog);
    // Hosted objects are destroyed in the order they were hosted: the processor before the
    // devices it drives, the analog supply before the DAQ it drives.
    processor_ = daqThread_.host(std::make_unique<RigProcessor>(config, d, psu.get(), analog));
    if (analog) {
        psu_ = daqThread_.host(std::move(psu));
    } else {
        psuThread_ = std::make_unique<IoThread>(QStringLiteral("psu-io"));
        psu_ = psuThread_->host(std::move(psu));
    }
    daq_ = daqThread_.host(std::move(daq));

    connect(processor_, &RigProcessor::processed, this, &InstrumentRig::onProcessed);
    connect(processor_, &RigProcessor::limitApplied, this, &LiveRig::limitApplied);
    connect(processor_, &RigProcessor::fault, this, &InstrumentRig::onDeviceFault);
    connect(processor_, &RigProcessor::controlEvent, this, &LiveRig::notice);
    connect(daq_, &DaqDevice::opened, this, &InstrumentRig::onDaqOpened);
    connect(daq_, &DaqDevice::fault, this, &InstrumentRig::onDeviceFault);
    connect(daq_, &DaqDevice::notice, this, &LiveRig::notice);  // e.g. the board's standalone program
    connect(psu_, &PowerSupply::opened, this, &InstrumentRig::onPsuOpened);
    connect(psu_, &PowerSupply::fault, this, &InstrumentRig::onDeviceFault);
    connect(daq_, &DaqDevice::streamingStarted, this, [this](double) {
        if (state_ != RigState::Starting) return;
        RigProcessor* r = processor_;
        post(r, [r] { r->arm(); });
        setState(RigState::Running);
        emit started(description());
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
    // The processor must not act on a supply whose thread is already gone (psuThread_ goes
    // first), so it stops watching before anything is destroyed.
    RigProcessor* r = processor_;
    QMetaObject::invokeMethod(r, [r] { r->end(); }, Qt::BlockingQueuedConnection);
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
    startHost_s_ = hostTime_s();
    setState(RigState::Starting);
    RigProcessor* r = processor_;
    DaqDevice* d = daq_;
    post(r, [r] { r->begin(); });  // same thread as the DAQ: done before it opens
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
    RigProcessor* r = processor_;
    post(r, [r] { r->end(); });
    post(p, [p] { p->zeroOutput(); });
    post(d, [d] { d->setOutput(0.0); });
}

void InstrumentRig::stop() {
    if (state_ == RigState::Idle) return;
    setState(RigState::Stopping);
    zeroEverything(); // first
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

void InstrumentRig::setDriveVoltage(double V) {
    if (state_ != RigState::Running) {
        if (V != 0.0) emit limitApplied(V, 0.0, QStringLiteral("the rig is not running: 0 V"));
        return;
    }
    // Limited on the DAQ's thread, which reports a clamp through limitApplied.
    RigProcessor* r = processor_;
    post(r, [r, V] { r->request(V); });
}

void InstrumentRig::playProgram(const Waveform& w, double wireR_ohm) {
    if (state_ != RigState::Running) {
        emit limitApplied(w.voltage(0.0), 0.0, QStringLiteral("the rig is not running: 0 V"));
        return;
    }
    RigProcessor* r = processor_;
    post(r, [r, w, wireR_ohm] { r->play(w, wireR_ohm); });
}

void InstrumentRig::playControl(std::shared_ptr<ctrl::ClosedLoop> loop, double wireR_ohm) {
    if (state_ != RigState::Running || !loop) {
        emit limitApplied(0.0, 0.0, QStringLiteral("the rig is not running: 0 V"));
        return;
    }
    RigProcessor* r = processor_;
    post(r, [r, loop, wireR_ohm] { r->playControl(loop, wireR_ohm); });
}

void InstrumentRig::reportFilterTemperature(double T_upper_C) {
    RigProcessor* r = processor_;
    post(r, [r, T_upper_C] { r->filterTemperature(T_upper_C); });
}

void InstrumentRig::watchHostBeat(dev::HostBeat beat) {
    RigProcessor* r = processor_;
    post(r, [r, beat] { r->watchHostBeat(beat); });
}

void InstrumentRig::holdProgram(bool hold) {
    RigProcessor* r = processor_;
    post(r, [r, hold] { r->hold(hold); });
}

void InstrumentRig::onProcessed(const RigBlockPtr& block) {
    // Handled on this thread: acknowledging it tells the DAQ (lock step of the as-fast-as-
    // possible simulation) and the processor's host-stall guard that the host is alive.
    DaqDevice* d = daq_;
    RigProcessor* r = processor_;
    const std::uint64_t last = block->samples.back().seq;
    post(d, [d, last] { d->acknowledge(last); });
    post(r, [r, last] { r->acknowledged(last); });
    emit samples(block);
}

void InstrumentRig::onDeviceFault(const DeviceFault& f) {
    DeviceFault g = f;
    g.t_s = f.t_s - startHost_s_;
    emit fault(g);
    if (!f.fatal || state_ == RigState::Idle) return;
    zeroEverything();
    if (state_ != RigState::Faulted) {
        setState(RigState::Faulted);
        DaqDevice* d = daq_;
        post(d, [d] { d->stopStreaming(); });
    }
}

} // namespace sma::dev
