#pragma once
// The Arduino DAQ over a serial port (devices/protocol/PROTOCOL.md).
//
// Open: resolve the port (path or USB identity), open it at the configured
// baud (a rate the port refuses is an error, never replaced), wait up to 2 s
// for the boot banner that follows the DTR reset, drop whatever came before it,
// handshake. Then stream, send output commands and keep the firmware's host
// watchdog fed. The link is declared lost on ResourceError, on repeated read
// errors (a dead pty peer makes QSerialPort spin on ReadError at 100 % CPU
// instead of reporting ResourceError) or on silence past the timeout; the port
// is then closed at once, the samples already delivered stay delivered, and
// open() may be called again (it finds the board again by its USB identity).
#include <QElapsedTimer>
#include <QSerialPort>
#include <QTimer>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "devices/daq/daq_device.h"
#include "devices/daq/serial_daq_config.h"
#include "devices/daq/usb_port_locator.h"
#include "devices/protocol/daq_messages.h"
#include "devices/protocol/frame_parser.h"
#include "devices/protocol/sequence_tracker.h"

namespace sma::dev {

class SerialDaq : public DaqDevice {
    Q_OBJECT
public:
    enum class State { Closed, WaitingBanner, Handshaking, Ready, Streaming };

    explicit SerialDaq(SerialDaqConfig config, QObject* parent = nullptr);
    ~SerialDaq() override;

    QString portName() const override { return path_.isEmpty() ? config_.port : path_; }
    State state() const { return state_; }
    proto::LinkStats linkStats() const { return parser_.stats(); }
    // Where open() looks for boards with a USB identity; tests replace it.
    void setPortLister(std::function<QList<PortCandidate>()> lister) { lister_ = std::move(lister); }

public slots:
    void open() override;
    void close() override;
    void startStreaming(double rateHz) override;
    void stopStreaming() override;
    void setOutput(double fraction) override;
    void setOutputLimit(double fraction) override;

private:
    struct Pending {
        std::uint16_t seq;
        proto::HostCommand cmd;
        qint64 sent_ms;
        bool retried;
    };

    void onReadyRead();
    void onPortError(QSerialPort::SerialPortError e);
    void onTick();
    void onFrame(const proto::Frame& f);
    void onMessage(const proto::DeviceMessage& m, std::uint16_t seq);
    static QString standaloneNotice(const proto::StandaloneMsg& a);
    void onIdentity(const proto::IdentityMsg& id);
    void onEstimate(const proto::OnboardEstimateMsg& e);
    void releaseHeld();
    void onNak(const proto::NakMsg& n);
    std::optional<Pending> takePending(std::uint16_t hostSeq);
    // counts: the three channels in ADC counts (means when n > 1).
    void onSample(std::uint32_t t_ms, const std::array<double, 3>& counts, std::uint16_t duty, int n,
                  std::uint16_t seq);
    void sendHello();
    void send(const proto::HostCommand& c, bool expectReply);
    void flushBlock();
    void lose(const QString& why);
    void failOpen(FaultKind kind, const QString& why);
    void report(FaultKind kind, const QString& why, bool fatal);
    void shutPort();
    qint64 now_ms() const { return clock_.elapsed(); }

    SerialDaqConfig config_;
    QSerialPort* port_;
    QTimer* tick_;
    QElapsedTimer clock_;
    std::function<QList<PortCandidate>()> lister_;
    State state_ = State::Closed;
    QString path_;
    proto::FrameParser parser_;
    proto::SequenceTracker seqTracker_;

    std::uint16_t hostSeq_ = 0;
    std::uint16_t helloSeq_ = 0;
    int helloAttempts_ = 0;
    qint64 stateSince_ms_ = 0;
    qint64 lastRx_ms_ = 0;
    std::uint64_t bytesAtLastRx_ = 0;
    qint64 lastTx_ms_ = 0;
    qint64 lastBlock_ms_ = 0;
    int readErrors_ = 0;
    bool losing_ = false;
    bool closing_ = false;
    std::vector<Pending> pending_;

    std::uint32_t pwmTop_ = 1023;
    std::uint32_t hardMaxDuty_ = 1023;
    double rateHz_ = 0.0;
    bool averaged_ = false; // the firmware granted kFeatureAveraged in the handshake
    bool onboard_ = false;  // the firmware granted an on-board EKF: each sample waits for its E frame
    std::uint64_t estimateFrames_ = 0; // E frames seen: they take frame numbers, not sample numbers
    std::optional<RawSample> held_;    // the last sample, until its E frame (or the next sample) arrives

    // Unwrapping the device's 32-bit millisecond clock and 16-bit frame numbers.
    bool haveSample_ = false;
    std::uint32_t lastTms_ = 0;
    std::uint64_t tHigh_ = 0;
    std::uint16_t lastSeq_ = 0;
    std::uint64_t seqHigh_ = 0;

    std::shared_ptr<RawSampleBlock> block_;
};

} // namespace sma::dev
