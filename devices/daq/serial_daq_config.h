#pragma once
// Settings of the Arduino DAQ link, a value snapshot (taken from the rig file).
#include <QString>

namespace sma::dev {

struct UsbIdentity {
    quint16 vendorId = 0;  // 0 = any
    quint16 productId = 0; // 0 = any
    QString serialNumber;  // empty = any
    bool isSet() const { return vendorId != 0 || productId != 0 || !serialNumber.isEmpty(); }
};

struct SerialDaqConfig {
    QString port;          // device path; may be empty when usb identifies the board
    UsbIdentity usb;       // used to find the board again after its path changed
    qint32 baud = 250000;  // PROTOCOL.md
    int bootTimeout_ms = 2000;      // DTR reset → boot banner
    int handshakeTimeout_ms = 500;  // H → I
    int handshakeAttempts = 3;
    int ackTimeout_ms = 300;        // any command → A/N
    int heartbeat_ms = 100;         // PROTOCOL.md: the firmware gives up after 300 ms
    int silenceTimeout_ms = 150;    // plus one sample period: link declared lost (≤ 250 ms total)
    int maxReadErrors = 10;         // consecutive ReadErrors (a dead pty peer spins on them)
    int blockInterval_ms = 20;      // samples are handed on at 50 blocks/s
    // Ask the firmware for averaged samples (P frames, PROTOCOL.md); firmware 1.0 ignores the
    // request and streams single conversions, which the driver takes as before.
    bool averagedSamples = true;
    // Ask the firmware to run its on-board EKF (PROTOCOL.md, "On-board estimate"): none, the
    // 2-state explicit form (3.6.1.2) or the 4-state augmented one (6.5). Rig file
    // daq.onboard_estimator: "none", "ekf-explicit", "ekf-aug".
    enum class Onboard { None, EkfExplicit, EkfAug };
    // None here (the driver's own default, the stream of firmware 1.1); a rig file asks for
    // ekf-explicit unless it says otherwise (RigConfig, docs/devices.md "The on-board EKF").
    Onboard onboard = Onboard::None;
    // The fastest stream the firmware runs its EKF at (SMA_ONBOARD_MAX_RATE_HZ, fw_config.h).
    static constexpr double kOnboardMaxRateHz = 100.0;
};

} // namespace sma::dev
