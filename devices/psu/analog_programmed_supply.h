#pragma once
// The thesis topology (7.2): the DAQ's PWM output, RC-filtered and inverted by
// a unity-gain op-amp (0…−5 V), programs the supply's analog input, which
// amplifies by 4 (4.2): V_out = gain · fraction · full scale. No SCPI, no
// measurement: the divider channels of the DAQ measure what the wire gets.
#include "devices/daq/daq_device.h"
#include "devices/psu/power_supply.h"
#include "devices/psu/supply_config.h"

namespace sma::dev {

class AnalogProgrammedSupply : public PowerSupply {
    Q_OBJECT
public:
    AnalogProgrammedSupply(DaqDevice* daq, const AnalogDriveConfig& cfg, QObject* parent = nullptr);
    QString portName() const override;
    bool measures() const override { return false; }
    double fractionFor(double V) const; // DAQ output fraction for a supply voltage

public slots:
    void open() override;
    void close() override;
    void setVoltage(double V) override;
    void setCurrentLimit(double) override {} // set on the supply's front panel in this mode
    void setOutputEnabled(bool on) override;
    void zeroOutput() override;

private:
    void drive(double fraction);
    DaqDevice* daq_;
    AnalogDriveConfig cfg_;
    bool enabled_ = false;
    double V_ = 0.0;
};

} // namespace sma::dev
