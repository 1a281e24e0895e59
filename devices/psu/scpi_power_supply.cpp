#include "devices/psu/scpi_power_supply.h"

#include <QThread>

#include <cmath>

#include "devices/common/host_clock.h"
#include "devices/common/sample_blocks.h"

namespace sma::dev {

namespace {
QByteArray volts(double V) { return QByteArray::number(V, 'f', 3); }
bool parseNumber(const QByteArray& s, double* v) {
    bool ok = false;
    *v = s.trimmed().toDouble(&ok);
    return ok && std::isfinite(*v);
}
} // namespace

ScpiPowerSupply::ScpiPowerSupply(ScpiConfig config, QObject* parent)
    : PowerSupply(parent), config_(std::move(config)), port_(new QSerialPort(this)), timer_(new QTimer(this)),
      currentLimit_A_(config_.currentLimit_A) {
    registerDeviceMetaTypes();
    qRegisterMetaType<PsuReading>();
    clock_.start();
    connect(port_, &QSerialPort::readyRead, this, &ScpiPowerSupply::onReadyRead);
    connect(port_, &QSerialPort::errorOccurred, this, &ScpiPowerSupply::onPortError);
    timer_->setInterval(5);
    connect(timer_, &QTimer::timeout, this, &ScpiPowerSupply::pump);
}

ScpiPowerSupply::~ScpiPowerSupply() {
    if (!port_->isOpen()) return;
    const QSignalBlocker quiet(this);
    close();
}

void ScpiPowerSupply::report(FaultKind kind, const QString& why, bool fatal) {
    DeviceFault f;
    f.device = QStringLiteral("PSU");
    f.port = config_.port;
    f.kind = kind;
    f.message = why;
    f.t_s = hostTime_s();
    f.fatal = fatal;
    emit fault(f);
}

void ScpiPowerSupply::shutPort() {
    timer_->stop();
    if (port_->isOpen()) port_->close();
    queue_.clear();
    inFlight_.reset();
    verifyPending_ = false;
    state_ = State::Closed;
}

void ScpiPowerSupply::open() {
    if (port_->isOpen()) shutPort();
    port_->setPortName(config_.port);
    if (config_.port.isEmpty() || !port_->open(QIODevice::ReadWrite)) {
        report(FaultKind::OpenFailed, QStringLiteral("cannot open: %1").arg(port_->errorString()), true);
        return;
    }
    if (config_.baud <= 0 || !port_->setBaudRate(config_.baud) || port_->baudRate() != config_.baud) {
        const QString why = port_->errorString();
        shutPort();
        report(FaultKind::OpenFailed, QStringLiteral("the port cannot do %1 baud: %2").arg(config_.baud).arg(why), true);
        return;
    }
    port_->setDataBits(QSerialPort::Data8);
    port_->setParity(QSerialPort::NoParity);
    port_->setStopBits(QSerialPort::OneStop);
    port_->setFlowControl(QSerialPort::NoFlowControl);
    port_->clear();
    rx_.clear();
    readErrors_ = 0;
    losing_ = false;
    state_ = State::Identifying;
    desiredV_ = sentV_ = 0.0;
    wantOutput_ = false;
    enqueue("*IDN?", [this](const QByteArray& r) { identity_ = QString::fromLatin1(r.trimmed()); });
    enqueue("*CLS");
    enqueue("OUTP OFF");
    enqueue("VOLT 0");
    enqueue("CURR " + QByteArray::number(currentLimit_A_, 'f', 4));
    if (config_.ovp_V) enqueue("VOLT:PROT " + volts(*config_.ovp_V));
    if (config_.ocp) enqueue("CURR:PROT:STAT ON");
    enqueue("SYST:ERR?", [this](const QByteArray& r) {
        if (!r.trimmed().startsWith("0") && !r.trimmed().startsWith("+0"))
            report(FaultKind::DeviceReported,
                   QStringLiteral("setup: %1 (OVP/OCP not supported by this supply?)").arg(QString::fromLatin1(r.trimmed())),
                   false);
        state_ = State::Ready;
        lastMeasure_ms_ = now_ms();
        emit opened(identity_);
    });
    timer_->start();
    pump();
}

void ScpiPowerSupply::close() {
    const bool wasOpen = port_->isOpen();
    if (wasOpen && !losing_) {
        // Heating off first, paced like every other command, bounded in time.
        queue_.clear();
        for (const char* c : {"VOLT 0", "OUTP OFF"}) {
            const qint64 wait = config_.minCommandInterval_ms - (now_ms() - lastSend_ms_);
            if (wait > 0) QThread::msleep(unsigned(wait));
            port_->write(QByteArray(c) + '\n');
            port_->waitForBytesWritten(100);
            lastSend_ms_ = now_ms();
            ++sent_;
        }
    }
    shutPort();
    if (wasOpen) emit closed();
}

void ScpiPowerSupply::enqueue(QByteArray text, std::function<void(const QByteArray&)> onReply, bool front) {
    Command c{std::move(text), std::move(onReply), false};
    if (front) queue_.push_front(std::move(c));
    else queue_.push_back(std::move(c));
}

void ScpiPowerSupply::transmit(Command c) {
    port_->write(c.text + '\n');
    lastSend_ms_ = now_ms();
    ++sent_;
    if (c.onReply) {
        inFlight_ = std::move(c);
        inFlightSince_ms_ = lastSend_ms_;
    }
}

void ScpiPowerSupply::setVoltage(double V) {
    desiredV_ = std::isfinite(V) && V > 0 ? V : 0.0;
}

void ScpiPowerSupply::setCurrentLimit(double A) {
    if (!(A > 0) || !port_->isOpen()) return;
    currentLimit_A_ = A;
    enqueue("CURR " + QByteArray::number(A, 'f', 4));
}

void ScpiPowerSupply::setOutputEnabled(bool on) {
    if (!port_->isOpen()) return;
    wantOutput_ = on;
    enqueue(on ? "OUTP ON" : "OUTP OFF");
}

void ScpiPowerSupply::zeroOutput() {
    desiredV_ = 0.0;
    wantOutput_ = false;
    if (!port_->isOpen()) return;
    // Ahead of everything still queued (set-points, polls): 0 V, output off, read back.
    queue_.clear();
    verifyPending_ = false;
    enqueue("VOLT?", [this](const QByteArray& r) {
        double v;
        if (parseNumber(r, &v) && std::abs(v) > config_.voltageResolution_V) {
            ++dropped_;
            sentV_ = v; // queueSetPoint() sends 0 again
        }
    });
    enqueue("OUTP OFF", {}, true);
    enqueue("VOLT 0", {}, true);
    sentV_ = 0.0;
    lastVolt_ms_ = now_ms();
    emit voltageApplied(0.0);
}

void ScpiPowerSupply::queueSetPoint() {
    const bool changed = std::abs(desiredV_ - sentV_) > config_.voltageResolution_V ||
                         (desiredV_ == 0.0 && sentV_ != 0.0);
    if (!changed || verifyPending_) return;
    if (desiredV_ != 0.0 && now_ms() - lastVolt_ms_ < qint64(1000.0 / config_.maxUpdateRate_Hz)) return;
    const double target = desiredV_;
    enqueue("VOLT " + volts(target));
    sentV_ = target;
    lastVolt_ms_ = now_ms();
    verifyPending_ = true;
    enqueue("VOLT?", [this, target](const QByteArray& r) {
        verifyPending_ = false;
        double v;
        if (!parseNumber(r, &v)) return;
        if (std::abs(v - target) > config_.voltageResolution_V * 0.5 + 1e-6) {
            // The supply dropped our VOLT: note it and let the next round send it again.
            ++dropped_;
            sentV_ = v;
            report(FaultKind::DeviceReported,
                   QStringLiteral("supply ignored 'VOLT %1' (reads %2 V): sent again").arg(target, 0, 'f', 3).arg(v, 0, 'f', 3),
                   false);
            return;
        }
        emit voltageApplied(v);
    });
}

void ScpiPowerSupply::queueMeasurement() {
    lastMeasure_ms_ = now_ms();
    enqueue("MEAS:VOLT?", [this](const QByteArray& r) { parseNumber(r, &lastMeasV_); });
    enqueue("MEAS:CURR?", [this](const QByteArray& r) {
        double i;
        if (parseNumber(r, &i)) emit measured(PsuReading{lastMeasV_, i, hostTime_s()});
    });
    enqueue("OUTP?", [this](const QByteArray& r) {
        const bool on = r.trimmed() == "1" || r.trimmed().toUpper() == "ON";
        if (wantOutput_ && !on) {
            wantOutput_ = false;
            desiredV_ = 0.0;
            enqueue("VOLT 0", {}, true); // nothing must come back on when the trip is cleared
            report(FaultKind::DeviceReported,
                   QStringLiteral("output switched off by the supply (protection trip?)"), true);
        }
    });
    enqueue("SYST:ERR?", [this](const QByteArray& r) {
        const QByteArray t = r.trimmed();
        if (t.startsWith("0") || t.startsWith("+0")) return;
        report(FaultKind::DeviceReported, QStringLiteral("supply error: %1").arg(QString::fromLatin1(t)), false);
        enqueue("SYST:ERR?", [this](const QByteArray& more) { // drain the error queue
            const QByteArray m = more.trimmed();
            if (!m.startsWith("0") && !m.startsWith("+0"))
                report(FaultKind::DeviceReported, QStringLiteral("supply error: %1").arg(QString::fromLatin1(m)), false);
        });
    });
}

void ScpiPowerSupply::pump() {
    if (!port_->isOpen() || losing_) return;
    const qint64 t = now_ms();
    if (inFlight_) {
        if (t - inFlightSince_ms_ < config_.timeout_ms) return;
        if (inFlight_->retried) {
            lose(QStringLiteral("no reply to '%1' within %2 ms, twice")
                     .arg(QString::fromLatin1(inFlight_->text))
                     .arg(config_.timeout_ms));
            return;
        }
        Command again = std::move(*inFlight_);
        inFlight_.reset();
        again.retried = true;
        queue_.push_front(std::move(again)); // a dropped query: ask once more
    }
    if (t - lastSend_ms_ < config_.minCommandInterval_ms) return;
    if (queue_.empty() && state_ == State::Ready) {
        queueSetPoint();
        if (queue_.empty() && t - lastMeasure_ms_ >= config_.measureInterval_ms) queueMeasurement();
    }
    if (queue_.empty()) return;
    Command c = std::move(queue_.front());
    queue_.pop_front();
    transmit(std::move(c));
}

void ScpiPowerSupply::onReadyRead() {
    if (losing_) return;
    rx_ += port_->readAll();
    readErrors_ = 0;
    if (rx_.size() > 65536) rx_.clear(); // a babbling port: no line is that long
    int nl;
    while ((nl = rx_.indexOf('\n')) >= 0) {
        const QByteArray line = rx_.left(nl);
        rx_.remove(0, nl + 1);
        onLine(line);
    }
}

void ScpiPowerSupply::onLine(const QByteArray& line) {
    if (!inFlight_) return; // unsolicited: ignore
    Command c = std::move(*inFlight_);
    inFlight_.reset();
    c.onReply(line);
    pump();
}

void ScpiPowerSupply::onPortError(QSerialPort::SerialPortError e) {
    if (e == QSerialPort::NoError || losing_ || !port_->isOpen()) return;
    const QString what = port_->errorString();
    if (e == QSerialPort::ResourceError) return lose(QStringLiteral("device removed (%1)").arg(what));
    if (e == QSerialPort::ReadError) {
        port_->clearError();
        if (++readErrors_ >= 10) lose(QStringLiteral("repeated read errors (%1): peer gone").arg(what));
        return;
    }
    if (e == QSerialPort::WriteError) return lose(QStringLiteral("write failed (%1)").arg(what));
    port_->clearError();
}

void ScpiPowerSupply::lose(const QString& why) {
    if (losing_) return;
    losing_ = true;
    timer_->stop();
    QMetaObject::invokeMethod(
        this,
        [this, why] {
            shutPort();
            losing_ = false;
            report(FaultKind::Lost, QStringLiteral("connection lost: %1").arg(why), true);
            emit closed();
        },
        Qt::QueuedConnection);
}

} // namespace sma::dev
