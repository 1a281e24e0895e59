#pragma once
// The supply's settings, as the rig file gives them (devices/rig/rig_config.h reads them
// into RigConfig). Owned by psu/: the drivers take them without knowing the rig, so psu/
// stays below rig/ (rig includes psu, never the reverse).
#include <QString>
#include <QtGlobal>

#include <optional>

namespace sma::dev {

struct AnalogDriveConfig {
    double gain = 4.0;             // supply output volts per volt at its input (inverted by the op-amp)
    double fullScale_V = 5.0;      // DAQ output at fraction 1 (PWM amplitude, Vcc)
};

struct ScpiConfig {
    QString port;
    qint32 baud = 9600;
    int minCommandInterval_ms = 50;   // supplies drop commands sent faster
    double voltageResolution_V = 0.01; // a new set-point is sent only when it moved more than this
    double maxUpdateRate_Hz = 10.0;
    int timeout_ms = 500;             // a query unanswered for this long is a fault
    double currentLimit_A = 1.0;      // CURR, the supply's own current limit
    std::optional<double> ovp_V;      // VOLT:PROT, where supported
    bool ocp = false;                 // CURR:PROT:STAT ON, where supported
    int measureInterval_ms = 200;     // MEAS:VOLT? / MEAS:CURR? polling
};

} // namespace sma::dev
