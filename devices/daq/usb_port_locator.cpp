#include "devices/daq/usb_port_locator.h"

#include <QSerialPortInfo>

namespace sma::dev {

QString describe(const UsbIdentity& id) {
    QString s = QStringLiteral("USB %1:%2")
                    .arg(id.vendorId, 4, 16, QLatin1Char('0'))
                    .arg(id.productId, 4, 16, QLatin1Char('0'));
    if (!id.serialNumber.isEmpty()) s += QStringLiteral(" serial %1").arg(id.serialNumber);
    return s;
}

static bool matches(const UsbIdentity& id, const PortCandidate& c) {
    if ((id.vendorId || id.productId) && !c.hasIds) return false;
    if (id.vendorId && c.vendorId != id.vendorId) return false;
    if (id.productId && c.productId != id.productId) return false;
    if (!id.serialNumber.isEmpty() && c.serialNumber != id.serialNumber) return false;
    return true;
}

std::optional<QString> choosePort(const QString& configuredPath, const UsbIdentity& id,
                                  const QList<PortCandidate>& candidates, QString* whyNot) {
    if (!id.isSet()) {
        if (configuredPath.isEmpty()) {
            if (whyNot) *whyNot = QStringLiteral("no port and no USB identity configured");
            return std::nullopt;
        }
        return configuredPath;
    }
    QList<QString> found;
    for (const PortCandidate& c : candidates)
        if (matches(id, c)) {
            if (!configuredPath.isEmpty() && c.path == configuredPath) return c.path;
            found.push_back(c.path);
        }
    if (found.size() == 1) return found.front();
    if (whyNot) {
        *whyNot = found.isEmpty()
                      ? (configuredPath.isEmpty() ? QStringLiteral("no port with %1").arg(describe(id))
                                                  : QStringLiteral("%1 is not a board with %2, and no other port has one")
                                                        .arg(configuredPath, describe(id)))
                      : QStringLiteral("%1 boards match %2 (%3): set the serial number")
                            .arg(found.size())
                            .arg(describe(id), QStringList(found).join(QStringLiteral(", ")));
    }
    return std::nullopt;
}

QList<PortCandidate> availablePorts() {
    QList<PortCandidate> out;
    for (const QSerialPortInfo& info : QSerialPortInfo::availablePorts()) {
        PortCandidate c;
        c.path = info.systemLocation();
        c.hasIds = info.hasVendorIdentifier() && info.hasProductIdentifier();
        c.vendorId = info.vendorIdentifier();
        c.productId = info.productIdentifier();
        c.serialNumber = info.serialNumber();
        out.push_back(c);
    }
    return out;
}

} // namespace sma::dev
