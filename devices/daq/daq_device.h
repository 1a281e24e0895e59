#pragma once
// A data-acquisition device: streams raw channel samples with its own clock and
// sample numbers, and drives one analog output (the heating drive). An object
// lives on its own I/O thread (IoThread); call its slots with post() or queued
// connections, listen to its signals with queued connections.
#include <QObject>
#include <QString>

#include <cstdint>

#include "devices/common/device_fault.h"
#include "devices/common/sample_blocks.h"

namespace sma::dev {

struct DaqInfo {
    QString port;        // where it was found
    QString identity;    // e.g. "SMADAQ 1.0.0 (protocol 1)"
    int adcBits = 10;
    double hardMaxOutputFraction = 1.0; // the device's own output limit
    double rateHz = 0.0;
};

class DaqDevice : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~DaqDevice() override = default;
    virtual QString portName() const = 0;

public slots:
    virtual void open() = 0;                        // → opened() or fault()
    virtual void close() = 0;                       // output 0 first; → closed()
    virtual void startStreaming(double rateHz) = 0; // → streamingStarted(actual rate) or fault()
    virtual void stopStreaming() = 0;               // output 0 first, then the stream stops
    virtual void setOutput(double fraction) = 0;    // 0..1 of full scale → outputApplied()
    virtual void setOutputLimit(double fraction) = 0; // device-side limit where supported
    // The consumer has processed the samples up to seq. Hardware ignores it; a
    // simulation running as fast as possible uses it to stay in lock step, so
    // control decisions (safety limits!) reach the plant in simulated time too.
    virtual void acknowledge(std::uint64_t seq) { (void)seq; }

signals:
    void opened(sma::dev::DaqInfo info);
    void streamingStarted(double rateHz);
    void streamingStopped();
    void samplesReady(sma::dev::RawBlockPtr block);
    void outputApplied(double fraction, bool clamped);
    void fault(sma::dev::DeviceFault fault);
    void closed();
    // What the device reports of itself for the session's log, not a fault (the Arduino's
    // standalone program starting or ending, PROTOCOL.md): the rig passes it on as a notice.
    void notice(QString text);
};

} // namespace sma::dev

Q_DECLARE_METATYPE(sma::dev::DaqInfo)
