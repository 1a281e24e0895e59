#include "devices/psu/analog_programmed_supply.h"

#include <algorithm>
#include <cmath>

#include "devices/common/io_thread.h"

namespace sma::dev {

AnalogProgrammedSupply::AnalogProgrammedSupply(DaqDevice* daq, const AnalogDriveConfig& cfg, QObject* parent)
    : PowerSupply(parent), daq_(daq), cfg_(cfg) {}

QString AnalogProgrammedSupply::portName() const {
    return QStringLiteral("analog input via DAQ %1").arg(daq_->portName());
}

double AnalogProgrammedSupply::fractionFor(double V) const {
    if (!std::isfinite(V) || V <= 0) return 0.0;
    return std::clamp(V / (cfg_.gain * cfg_.fullScale_V), 0.0, 1.0);
}

void AnalogProgrammedSupply::drive(double fraction) {
    DaqDevice* d = daq_;
    post(d, [d, fraction] { d->setOutput(fraction); }); // the DAQ may live on another thread
}

void AnalogProgrammedSupply::open() {
    emit opened(QStringLiteral("analog programming, gain %1 (inverted input), %2 V full scale")
                    .arg(cfg_.gain)
                    .arg(cfg_.gain * cfg_.fullScale_V));
}

void AnalogProgrammedSupply::close() {
    zeroOutput();
    emit closed();
}

void AnalogProgrammedSupply::setVoltage(double V) {
    V_ = std::isfinite(V) && V > 0 ? V : 0.0;
    const double f = enabled_ ? fractionFor(V_) : 0.0;
    drive(f);
    emit voltageApplied(enabled_ ? f * cfg_.gain * cfg_.fullScale_V : 0.0);
}

void AnalogProgrammedSupply::setOutputEnabled(bool on) {
    enabled_ = on;
    setVoltage(V_);
}

void AnalogProgrammedSupply::zeroOutput() {
    V_ = 0.0;
    drive(0.0);
    emit voltageApplied(0.0);
}

} // namespace sma::dev
