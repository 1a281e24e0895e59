#pragma once
// A programmable supply over SCPI on a serial / USB-CDC port (*IDN?, VOLT,
// CURR, OUTP ON|OFF, MEAS:VOLT?, MEAS:CURR?, SYST:ERR?, VOLT:PROT, CURR:PROT:STAT).
//
// Supplies drop commands that come too fast, so everything goes through one
// paced queue: at most one command per min interval, one query in flight, a
// new set-point only when it moved by more than the resolution and at most at
// the configured update rate (the latest request wins). Every set-point is read
// back (VOLT?) and resent when the supply dropped it; SYST:ERR? and OUTP? are
// polled so an error or a protection trip is reported. A query unanswered in
// time is retried once, then the supply is declared lost.
#include <QByteArray>
#include <QElapsedTimer>
#include <QSerialPort>
#include <QTimer>

#include <deque>
#include <functional>
#include <optional>

#include "devices/psu/power_supply.h"
#include "devices/psu/supply_config.h"

namespace sma::dev {

class ScpiPowerSupply : public PowerSupply {
    Q_OBJECT
public:
    enum class State { Closed, Identifying, Ready };

    explicit ScpiPowerSupply(ScpiConfig config, QObject* parent = nullptr);
    ~ScpiPowerSupply() override;
    QString portName() const override { return config_.port; }
    bool measures() const override { return true; }
    State state() const { return state_; }
    int droppedCommands() const { return dropped_; } // set-points the read-back caught
    int commandsSent() const { return sent_; }

public slots:
    void open() override;
    void close() override;
    void setVoltage(double V) override;
    void setCurrentLimit(double A) override;
    void setOutputEnabled(bool on) override;
    void zeroOutput() override;

private:
    struct Command {
        QByteArray text;
        std::function<void(const QByteArray&)> onReply; // empty: no reply expected
        bool retried = false;
    };
    void enqueue(QByteArray text, std::function<void(const QByteArray&)> onReply = {}, bool front = false);
    void pump();
    void transmit(Command c);
    void onReadyRead();
    void onPortError(QSerialPort::SerialPortError e);
    void onLine(const QByteArray& line);
    void queueSetPoint();
    void queueMeasurement();
    void lose(const QString& why);
    void report(FaultKind kind, const QString& why, bool fatal);
    void shutPort();
    qint64 now_ms() const { return clock_.elapsed(); }

    ScpiConfig config_;
    QSerialPort* port_;
    QTimer* timer_;
    QElapsedTimer clock_;
    State state_ = State::Closed;
    std::deque<Command> queue_;
    std::optional<Command> inFlight_;
    qint64 inFlightSince_ms_ = 0;
    qint64 lastSend_ms_ = -1000000;
    qint64 lastVolt_ms_ = -1000000;
    qint64 lastMeasure_ms_ = 0;
    QByteArray rx_;
    int readErrors_ = 0;
    bool losing_ = false;

    double desiredV_ = 0.0;
    double sentV_ = 0.0;      // last VOLT the supply confirmed (or we sent and trust)
    bool verifyPending_ = false;
    bool wantOutput_ = false;
    double currentLimit_A_;
    double lastMeasV_ = 0.0;
    QString identity_;
    int dropped_ = 0;
    int sent_ = 0;
};

} // namespace sma::dev
