#include "devices/daq/serial_daq.h"

#include <algorithm>
#include <cmath>

#include "devices/common/host_clock.h"

namespace sma::dev {

using namespace proto;

SerialDaq::SerialDaq(SerialDaqConfig config, QObject* parent)
    : DaqDevice(parent), config_(std::move(config)), port_(new QSerialPort(this)), tick_(new QTimer(this)),
      lister_(&availablePorts) {
    registerDeviceMetaTypes();
    clock_.start();
    connect(port_, &QSerialPort::readyRead, this, &SerialDaq::onReadyRead);
    connect(port_, &QSerialPort::errorOccurred, this, &SerialDaq::onPortError);
    tick_->setInterval(std::max(5, std::min(config_.blockInterval_ms, 25)));
    connect(tick_, &QTimer::timeout, this, &SerialDaq::onTick);
}

SerialDaq::~SerialDaq() {
    if (!port_->isOpen()) return;
    const QSignalBlocker quiet(this); // nobody listens to a device being destroyed
    close();
}

void SerialDaq::report(FaultKind kind, const QString& why, bool fatal) {
    DeviceFault f;
    f.device = QStringLiteral("DAQ");
    f.port = portName();
    f.kind = kind;
    f.message = why;
    f.t_s = hostTime_s();
    f.fatal = fatal;
    emit fault(f);
}

void SerialDaq::failOpen(FaultKind kind, const QString& why) {
    shutPort();
    report(kind, why, true);
}

void SerialDaq::open() {
    if (state_ != State::Closed) close();
    QString whyNot;
    auto path = choosePort(config_.port, config_.usb, config_.usb.isSet() ? lister_() : QList<PortCandidate>{},
                           &whyNot);
    if (!path) {
        report(FaultKind::OpenFailed, QStringLiteral("cannot find the board: %1").arg(whyNot), true);
        return;
    }
    path_ = *path;
    if (config_.baud <= 0) {
        failOpen(FaultKind::OpenFailed, QStringLiteral("invalid baud rate %1").arg(config_.baud));
        return;
    }
    port_->setPortName(path_);
    // Opening raises DTR, which resets an Uno: its boot banner follows.
    if (!port_->open(QIODevice::ReadWrite)) {
        failOpen(FaultKind::OpenFailed, QStringLiteral("cannot open: %1").arg(port_->errorString()));
        return;
    }
    if (!port_->setBaudRate(config_.baud) || port_->baudRate() != config_.baud) {
        failOpen(FaultKind::OpenFailed,
                 QStringLiteral("the port cannot do %1 baud: %2").arg(config_.baud).arg(port_->errorString()));
        return;
    }
    if (!port_->setDataBits(QSerialPort::Data8) || !port_->setParity(QSerialPort::NoParity) ||
        !port_->setStopBits(QSerialPort::OneStop) || !port_->setFlowControl(QSerialPort::NoFlowControl)) {
        failOpen(FaultKind::OpenFailed, QStringLiteral("cannot set 8N1: %1").arg(port_->errorString()));
        return;
    }
    parser_ = FrameParser{};
    seqTracker_.reset();
    pending_.clear();
    readErrors_ = 0;
    losing_ = false;
    haveSample_ = false;
    block_.reset();
    state_ = State::WaitingBanner;
    stateSince_ms_ = lastRx_ms_ = lastTx_ms_ = lastBlock_ms_ = now_ms();
    tick_->start();
    onReadyRead(); // bytes may already be waiting (a board that was reset before we looked)
}

void SerialDaq::shutPort() {
    tick_->stop();
    if (port_->isOpen()) port_->close();
    pending_.clear();
    state_ = State::Closed;
}

void SerialDaq::close() {
    releaseHeld();
    flushBlock();
    const bool wasOpen = port_->isOpen();
    if (wasOpen && (state_ == State::Ready || state_ == State::Streaming)) {
        send({cmd::Output, 0u}, false); // heating off first
        send({cmd::Stop, std::nullopt}, false);
        closing_ = true; // waitForBytesWritten may dispatch readyRead: ignore it
        port_->waitForBytesWritten(50); // bounded: we are on the I/O thread
        closing_ = false;
    }
    shutPort();
    if (wasOpen) emit closed();
}

void SerialDaq::send(const HostCommand& c, bool expectReply) {
    if (!port_->isOpen()) return;
    const std::uint16_t seq = ++hostSeq_;
    const std::string text = encodeHostCommand(seq, c);
    port_->write(text.data(), qint64(text.size()));
    lastTx_ms_ = now_ms();
    if (expectReply) pending_.push_back({seq, c, lastTx_ms_, false});
}

void SerialDaq::sendHello() {
    ++helloAttempts_;
    helloSeq_ = hostSeq_ + 1;
    // Asking costs nothing with an old board: firmware 1.0 ignores the argument of H.
    std::uint32_t features = config_.averagedSamples ? kFeatureAveraged : 0u;
    if (config_.onboard == SerialDaqConfig::Onboard::EkfExplicit) features |= kFeatureEkfExplicit;
    if (config_.onboard == SerialDaqConfig::Onboard::EkfAug) features |= kFeatureEkfAug;
    send({cmd::Hello, features != 0 ? std::optional<std::uint32_t>(features) : std::nullopt}, false);
    state_ = State::Handshaking;
    stateSince_ms_ = now_ms();
}

void SerialDaq::startStreaming(double rateHz) {
    if (state_ != State::Ready && state_ != State::Streaming) {
        report(FaultKind::CommandRejected, QStringLiteral("cannot stream: not connected"), false);
        return;
    }
    const long r = std::lround(rateHz);
    if (!(rateHz > 0) || r < 10 || r > 500 || 1000 % r != 0 || std::abs(rateHz - double(r)) > 1e-9) {
        report(FaultKind::CommandRejected,
               QStringLiteral("sampling rate %1 Hz not supported (10-500 Hz dividing 1000 Hz)").arg(rateHz), false);
        return;
    }
    send({cmd::Rate, std::uint32_t(r)}, true);
    send({cmd::Go, std::nullopt}, true);
    state_ = State::Streaming;
    stateSince_ms_ = lastRx_ms_ = now_ms();
}

void SerialDaq::stopStreaming() {
    if (state_ != State::Streaming && state_ != State::Ready) return;
    send({cmd::Output, 0u}, true); // output first
    send({cmd::Stop, std::nullopt}, true);
    releaseHeld();
    flushBlock();
    state_ = State::Ready;
    stateSince_ms_ = now_ms();
}

void SerialDaq::setOutput(double fraction) {
    if (state_ != State::Ready && state_ != State::Streaming) {
        if (fraction != 0.0)
            report(FaultKind::CommandRejected, QStringLiteral("output not set: not connected"), false);
        return;
    }
    if (!std::isfinite(fraction)) fraction = 0.0;
    fraction = std::clamp(fraction, 0.0, 1.0);
    send({cmd::Output, std::uint32_t(std::lround(fraction * pwmTop_))}, true);
}

void SerialDaq::setOutputLimit(double fraction) {
    if (state_ != State::Ready && state_ != State::Streaming) return;
    if (!std::isfinite(fraction)) fraction = 0.0;
    fraction = std::clamp(fraction, 0.0, 1.0);
    const auto duty = std::min<std::uint32_t>(std::uint32_t(std::floor(fraction * pwmTop_)), hardMaxDuty_);
    send({cmd::Limit, duty}, true);
}

void SerialDaq::onReadyRead() {
    if (!port_->isOpen() || losing_ || closing_) return;
    char buf[4096];
    // Bounded per call: a flood is worked off over several event-loop turns
    // instead of starving the timers.
    for (int round = 0; round < 16; ++round) {
        const qint64 n = port_->read(buf, sizeof buf);
        if (n <= 0) break;
        readErrors_ = 0;
        const State before = state_;
        for (qint64 i = 0; i < n && port_->isOpen(); ++i) {
            if (parser_.push(buf[i])) onFrame(parser_.frame());
            if (before == State::WaitingBanner && state_ != State::WaitingBanner) {
                // Banner seen: whatever followed it in this read is stale too.
                break;
            }
        }
        if (!port_->isOpen()) return;
    }
}

void SerialDaq::onPortError(QSerialPort::SerialPortError e) {
    if (e == QSerialPort::NoError || losing_ || !port_->isOpen()) return;
    if (e == QSerialPort::ResourceError) {
        lose(QStringLiteral("device removed (%1)").arg(port_->errorString()));
        return;
    }
    if (e == QSerialPort::ReadError) {
        const QString what = port_->errorString();
        port_->clearError();
        if (++readErrors_ >= config_.maxReadErrors)
            lose(QStringLiteral("%1 read errors in a row (%2): peer gone").arg(readErrors_).arg(what));
        return;
    }
    if (e == QSerialPort::WriteError) {
        lose(QStringLiteral("write failed (%1)").arg(port_->errorString()));
        return;
    }
    if (e == QSerialPort::TimeoutError) return; // only from the blocking waits
    report(FaultKind::DeviceReported, QStringLiteral("serial error: %1").arg(port_->errorString()), false);
    port_->clearError();
}

void SerialDaq::lose(const QString& why) {
    if (losing_) return;
    losing_ = true;
    // Close in the next event-loop turn, outside QSerialPort's own signal emission;
    // the spinning read notifier dies with the close.
    QMetaObject::invokeMethod(
        this,
        [this, why] {
            releaseHeld();
            flushBlock(); // every sample received so far goes out before the fault
            const bool streaming = state_ == State::Streaming;
            shutPort();
            losing_ = false;
            report(FaultKind::Lost,
                   QStringLiteral("connection lost: %1%2")
                       .arg(why, streaming ? QStringLiteral("; the firmware sets its output to 0 within 300 ms")
                                           : QString()),
                   true);
            emit closed();
        },
        Qt::QueuedConnection);
    tick_->stop();
}

void SerialDaq::onTick() {
    if (!port_->isOpen() || losing_) return;
    const qint64 t = now_ms();
    switch (state_) {
    case State::WaitingBanner:
        if (t - stateSince_ms_ >= config_.bootTimeout_ms) {
            // No banner: the board may not reset on open (no DTR) - try the handshake anyway.
            helloAttempts_ = 0;
            parser_.resetFrameState();
            sendHello();
        }
        return;
    case State::Handshaking:
        if (t - stateSince_ms_ >= config_.handshakeTimeout_ms) {
            if (helloAttempts_ >= config_.handshakeAttempts) {
                failOpen(FaultKind::HandshakeFailed,
                         QStringLiteral("no identity reply after %1 handshake attempts (%2 bytes received, %3 "
                                        "rejected frames): not an SMA DAQ, wrong baud rate, or firmware missing")
                             .arg(helloAttempts_)
                             .arg(parser_.stats().bytes)
                             .arg(parser_.stats().rejected()));
                emit closed();
            } else {
                sendHello();
            }
        }
        return;
    case State::Ready:
    case State::Streaming: {
        const bool streaming = state_ == State::Streaming;
        const double period_ms = streaming && rateHz_ > 0 ? 1000.0 / rateHz_ : double(config_.heartbeat_ms);
        if (t - lastRx_ms_ > config_.silenceTimeout_ms + qint64(period_ms)) {
            const std::uint64_t junk = parser_.stats().bytes - bytesAtLastRx_;
            lose(junk == 0 ? QStringLiteral("no data for %1 ms").arg(t - lastRx_ms_)
                           : QStringLiteral("no valid frame for %1 ms, only %2 bytes of garbage (wrong baud "
                                            "rate, noise, or another device?)")
                                 .arg(t - lastRx_ms_)
                                 .arg(junk));
            return;
        }
        for (Pending& p : pending_) {
            if (t - p.sent_ms < config_.ackTimeout_ms) continue;
            if (p.retried) {
                const char c = p.cmd.cmd;
                pending_.clear();
                lose(QStringLiteral("command '%1' not answered, twice").arg(QChar(c)));
                return;
            }
            // One retry: a command can be lost to a corrupted byte on a live link.
            const HostCommand again = p.cmd;
            send(again, false); // does not touch pending_
            p.retried = true;
            p.sent_ms = t;
            p.seq = hostSeq_; // the retry is answered under its new number
        }
        if (t - lastTx_ms_ >= config_.heartbeat_ms) {
            // Streaming: samples prove the device alive, K feeds its watchdog.
            // Idle: Q also makes it answer, so silence is detected when idle too.
            send({streaming ? cmd::Heartbeat : cmd::Query, std::nullopt}, false);
        }
        if (t - lastBlock_ms_ >= config_.blockInterval_ms) flushBlock();
        return;
    }
    case State::Closed:
        return;
    }
}

void SerialDaq::onFrame(const Frame& f) {
    auto m = decodeDeviceMessage(f);
    if (!m) {
        ++parser_.stats().malformed;
        return;
    }
    if (state_ == State::WaitingBanner) {
        if (!std::holds_alternative<BannerMsg>(*m)) return; // stale input from before the reset
        port_->clear(QSerialPort::Input);
        parser_.resetFrameState();
        helloAttempts_ = 0;
        sendHello();
        return;
    }
    lastRx_ms_ = now_ms();
    bytesAtLastRx_ = parser_.stats().bytes;
    seqTracker_.observe(f.seq(), parser_.stats());
    onMessage(*m, f.seq());
}

// The M frame as a line for the log: the board ran its own program (thesis Fig. 7.7), which a host
// connecting afterwards should see in its recording.
QString SerialDaq::standaloneNotice(const StandaloneMsg& a) {
    const QString text = QString::fromStdString(a.text);
    const double s = a.ms / 1000.0;
    if (!a.end) return QStringLiteral("board: standalone program %1 running, ends at %2 s").arg(text).arg(s);
    QString why = text;
    if (text == QLatin1String("TIME")) why = QStringLiteral("its end or the maximum run time");
    else if (text == QLatin1String("TEMP")) why = QStringLiteral("the estimated temperature reached the limit");
    else if (text == QLatin1String("EST")) why = QStringLiteral("the on-board estimate diverged");
    else if (text == QLatin1String("HOST")) why = QStringLiteral("a host frame arrived");
    return QStringLiteral("board: standalone program ended after %1 s at 0 V (%2: %3)").arg(s).arg(text, why);
}

void SerialDaq::onMessage(const DeviceMessage& m, std::uint16_t seq) {
    if (const auto* s = std::get_if<SampleMsg>(&m)) {
        if (state_ == State::Streaming)
            onSample(s->t_ms, {double(s->adc[0]), double(s->adc[1]), double(s->adc[2])}, s->duty, 1, seq);
        return;
    }
    if (const auto* p = std::get_if<AveragedSampleMsg>(&m)) {
        if (state_ == State::Streaming)
            onSample(p->t_ms, {p->tenths[0] / 10.0, p->tenths[1] / 10.0, p->tenths[2] / 10.0}, p->duty, p->n, seq);
        return;
    }
    if (const auto* e = std::get_if<OnboardEstimateMsg>(&m)) {
        ++estimateFrames_;
        if (state_ == State::Streaming) onEstimate(*e);
        return;
    }
    if (const auto* id = std::get_if<IdentityMsg>(&m)) {
        onIdentity(*id);
        return;
    }
    if (const auto* a = std::get_if<AckMsg>(&m)) {
        if (!takePending(a->hostSeq)) return;
        switch (a->cmd) {
        case cmd::Output: emit outputApplied(double(a->value) / double(pwmTop_), a->clamped); break;
        case cmd::Rate: rateHz_ = a->value; break;
        case cmd::Go: rateHz_ = a->value; emit streamingStarted(rateHz_); break;
        case cmd::Stop: emit streamingStopped(); break;
        default: break;
        }
        return;
    }
    if (const auto* n = std::get_if<NakMsg>(&m)) {
        onNak(*n);
        return;
    }
    if (const auto* f = std::get_if<FaultMsg>(&m)) {
        if (f->code == "WDT")
            report(FaultKind::DeviceWatchdog,
                   QStringLiteral("firmware watchdog: no host frame for %1 ms, output set to 0").arg(f->value), false);
        else
            report(FaultKind::DeviceReported,
                   QStringLiteral("device fault %1 (%2)").arg(QString::fromStdString(f->code)).arg(f->value), false);
        return;
    }
    if (const auto* a = std::get_if<StandaloneMsg>(&m)) {
        emit notice(standaloneNotice(*a));
        return;
    }
    if (std::holds_alternative<BannerMsg>(m)) {
        releaseHeld();
        flushBlock();
        shutPort();
        report(FaultKind::DeviceReset, QStringLiteral("the board rebooted while in use (output is 0 after reset)"),
               true);
        emit closed();
        return;
    }
    // StatusMsg: liveness only (lastRx_ms_ already updated).
    (void)seq;
}

// The answer to our hello: the protocol must match; then the board's PWM range, hard duty limit,
// rate and features are what the host works with.
void SerialDaq::onIdentity(const IdentityMsg& id) {
    if (state_ != State::Handshaking || id.hostSeq != helloSeq_) return; // an answer to an older hello
    if (id.name != kDeviceName || id.proto != kProtocolVersion) {
        failOpen(FaultKind::HandshakeFailed,
                 QStringLiteral("device says %1 protocol %2; expected %3 protocol %4")
                     .arg(QString::fromStdString(id.name))
                     .arg(id.proto)
                     .arg(QString::fromLatin1(kDeviceName))
                     .arg(kProtocolVersion));
        emit closed();
        return;
    }
    pwmTop_ = std::max<std::uint32_t>(1, id.pwmTop);
    hardMaxDuty_ = std::min(id.hardMaxDuty, pwmTop_);
    rateHz_ = id.rateHz;
    averaged_ = config_.averagedSamples && id.features && (*id.features & kFeatureAveraged);
    onboard_ = id.features && (*id.features & (kFeatureEkfExplicit | kFeatureEkfAug));
    estimateFrames_ = 0;
    held_.reset();
    state_ = State::Ready;
    stateSince_ms_ = now_ms();
    seqTracker_.reset();
    DaqInfo info;
    info.port = path_;
    info.identity = QStringLiteral("%1 %2 (protocol %3%4)")
                        .arg(QString::fromStdString(id.name), QString::fromStdString(id.firmware))
                        .arg(id.proto)
                        .arg(averaged_ ? QStringLiteral(", averaged ADC") : QString()) +
                    (!onboard_                                 ? QString()
                     : (*id.features & kFeatureEkfAug) != 0u ? QStringLiteral(" + on-board ekf-aug")
                                                             : QStringLiteral(" + on-board ekf-explicit"));
    info.adcBits = int(id.adcBits);
    info.hardMaxOutputFraction = double(hardMaxDuty_) / double(pwmTop_);
    info.rateHz = rateHz_;
    emit opened(info);
}

// The command a device's ack or nak answers, taken off the pending list (none: a late answer).
std::optional<SerialDaq::Pending> SerialDaq::takePending(std::uint16_t hostSeq) {
    auto it = std::find_if(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.seq == hostSeq; });
    if (it == pending_.end()) return std::nullopt;
    Pending p = *it;
    pending_.erase(it);
    return p;
}

void SerialDaq::onNak(const NakMsg& n) {
    if (!takePending(n.hostSeq)) return;
    report(FaultKind::CommandRejected,
           QStringLiteral("device rejected command '%1' (code %2)").arg(QChar(n.cmd)).arg(n.code), false);
    if (n.cmd == cmd::Rate) { // the stream must not run at a rate nobody asked for
        send({cmd::Output, 0u}, true);
        send({cmd::Stop, std::nullopt}, true);
        state_ = State::Ready;
    }
}

void SerialDaq::onSample(std::uint32_t t_ms, const std::array<double, 3>& counts, std::uint16_t duty, int n,
                         std::uint16_t seq) {
    if (!haveSample_) {
        haveSample_ = true;
        tHigh_ = 0;
        seqHigh_ = 0;
    } else {
        if (t_ms < lastTms_ && lastTms_ - t_ms > 0x80000000u) tHigh_ += 0x100000000ull; // 49.7-day wrap
        if (seq < lastSeq_ && lastSeq_ - seq > 0x8000) seqHigh_ += 0x10000;
    }
    lastTms_ = t_ms;
    lastSeq_ = seq;
    if (!block_) {
        block_ = std::make_shared<RawSampleBlock>();
        block_->samples.reserve(64);
    }
    RawSample r;
    // The sample number is the frame number less the E frames before it (PROTOCOL.md).
    r.seq = seqHigh_ + seq - estimateFrames_;
    r.t_s = double(tHigh_ + t_ms) * 1e-3;
    for (int i = 0; i < kDaqChannels; ++i) r.counts[std::size_t(i)] = counts[std::size_t(i)];
    r.outputFraction = double(duty) / double(pwmTop_);
    r.adcAverages = n;
    releaseHeld(); // its E frame was lost: the sample goes on without the board's estimate
    if (onboard_) {
        held_ = r;
        return;
    }
    block_->samples.push_back(r);
    if (block_->samples.size() >= 256) flushBlock();
}

void SerialDaq::releaseHeld() {
    if (!held_) return;
    if (!block_) {
        block_ = std::make_shared<RawSampleBlock>();
        block_->samples.reserve(64);
    }
    block_->samples.push_back(*held_);
    held_.reset();
    if (block_->samples.size() >= 256) flushBlock();
}

// The board's estimate of the held sample (same device time), in the host's units.
void SerialDaq::onEstimate(const OnboardEstimateMsg& e) {
    if (!held_ || e.t_ms != lastTms_) return;
    OnboardEstimate& o = held_->onboard;
    o.T_C = e.T_C;
    o.sigma_MPa = e.sigma_MPa;
    o.delta_mm = e.delta_mm;
    o.P_T = e.P_T;
    o.P_sigma = e.P_sigma;
    o.zone = e.zone;
    o.diverged = e.diverged;
    o.step_us = e.step_us;
    if (e.augmented) {
        o.alpha1 = e.alpha1;
        o.alpha2 = e.alpha2;
    }
    releaseHeld();
}

void SerialDaq::flushBlock() {
    lastBlock_ms_ = now_ms();
    if (!block_ || block_->samples.empty()) return;
    block_->link = parser_.stats();
    RawBlockPtr out = std::move(block_);
    block_.reset();
    emit samplesReady(out);
}

} // namespace sma::dev
