#pragma once
// A device problem as the rest of the app sees it: which device, which port,
// what happened and when. Every message names the port (issue 5 §7).
#include <QMetaType>
#include <QString>

namespace sma::dev {

enum class FaultKind {
    OpenFailed,       // port missing, busy, or a setting it cannot do (e.g. the baud rate)
    HandshakeFailed,  // no banner/identity, wrong device or protocol version
    Lost,             // unplugged, peer died, repeated read errors, or silent past the timeout
    Timeout,          // a command was not answered in time
    CommandRejected,  // the device refused a command
    DeviceWatchdog,   // the firmware's host watchdog fired: output went to 0 there
    DeviceReset,      // the device rebooted while in use
    DeviceReported,   // the instrument reported an error (e.g. SCPI SYST:ERR?, OCP trip)
    LimitExceeded,    // a safety limit of the rig file stopped the heating
    HostStalled,      // the application stopped taking samples: the rig zeroed the heating itself
};

struct DeviceFault {
    QString device;   // "DAQ", "PSU", "Rig"
    QString port;     // device path, "simulated", file name...
    FaultKind kind = FaultKind::Lost;
    QString message;  // what happened, in words
    double t_s = 0.0; // seconds since the rig started (monotonic host clock)
    bool fatal = true; // the device cannot go on without a reconnect

    QString describe() const {
        return QStringLiteral("%1 %2: %3 (at t = %4 s)").arg(device, port, message).arg(t_s, 0, 'f', 3);
    }
};

} // namespace sma::dev

Q_DECLARE_METATYPE(sma::dev::DeviceFault)
