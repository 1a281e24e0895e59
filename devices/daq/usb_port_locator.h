#pragma once
// Finds the serial port of a board by its USB identity, so a reconnect finds the
// same board even if it came back as /dev/ttyACM1 instead of /dev/ttyACM0.
#include <QList>
#include <QString>

#include <optional>

#include "devices/daq/serial_daq_config.h"

namespace sma::dev {

struct PortCandidate {
    QString path;
    quint16 vendorId = 0;
    quint16 productId = 0;
    bool hasIds = false;
    QString serialNumber;
};

// Pure matching: the configured path when no identity is set; otherwise the one
// candidate matching the identity (the configured path wins a tie). nullopt and
// a reason when nothing or more than one board matches.
std::optional<QString> choosePort(const QString& configuredPath, const UsbIdentity& id,
                                  const QList<PortCandidate>& candidates, QString* whyNot);

QList<PortCandidate> availablePorts(); // QSerialPortInfo
QString describe(const UsbIdentity& id); // "USB 2341:0043 serial 7563..."

} // namespace sma::dev
