#pragma once
// A programmable supply that heats the wire: a voltage set-point, a current
// limit, output on/off, and measured V and I where the hardware has them.
// Lives on its own I/O thread like the DAQ; zeroOutput() is the safety path:
// it bypasses every rate limit and deadband.
#include <QObject>
#include <QString>

#include "devices/common/device_fault.h"

namespace sma::dev {

struct PsuReading {
    double V_V = 0.0;
    double I_A = 0.0;
    double t_s = 0.0; // host clock (hostTime_s)
};

class PowerSupply : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~PowerSupply() override = default;
    virtual QString portName() const = 0;
    virtual bool measures() const = 0; // has MEAS:VOLT?/MEAS:CURR?

public slots:
    virtual void open() = 0;                    // → opened(identity) or fault()
    virtual void close() = 0;                   // 0 V and output off first; → closed()
    virtual void setVoltage(double V) = 0;      // may be paced/coalesced; → voltageApplied()
    virtual void setCurrentLimit(double A) = 0;
    virtual void setOutputEnabled(bool on) = 0;
    virtual void zeroOutput() = 0;              // 0 V now, then output off

signals:
    void opened(QString identity);
    void voltageApplied(double V);
    void measured(sma::dev::PsuReading reading);
    void fault(sma::dev::DeviceFault fault);
    void closed();
};

} // namespace sma::dev

Q_DECLARE_METATYPE(sma::dev::PsuReading)
