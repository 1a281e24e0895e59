#pragma once
// Runs the real firmware ELF in tools/simavr_host (simavr ATmega328P, UART0 on
// a pty) for the firmware-in-the-loop tests. available() is false when the
// build has no firmware or no simavr; the tests then skip, saying why.
#include <QProcess>
#include <QString>
#include <QStringList>

#include <optional>
#include <string>
#include <vector>

namespace sma::dev::test {

class SimavrBoard {
public:
    static bool available(QString* whyNot);
    // extraArgs e.g. {"--fast"} or {"--loopback", "20"}.
    explicit SimavrBoard(const QStringList& extraArgs = {});
    ~SimavrBoard();

    bool started() const { return !pty_.isEmpty(); }
    const QString& pty() const { return pty_; }
    void setAdc(int channel, int millivolts);
    // Successive conversions of the channel read these inputs in turn, cycling (simavr_host adcseq).
    void setAdcSequence(int channel, const std::vector<int>& millivolts);
    // OCR1A and whether OC1A is connected (COM1A1), read from the simulated registers.
    std::optional<std::pair<int, bool>> duty(int timeout_ms = 1000);
    std::optional<double> simTime_s(int timeout_ms = 1000);
    void kill(); // like pulling the USB cable: the pty closes
    // Any sma_simavr_host command ("play", "steps?"); with a prefix, waits for its reply line.
    std::optional<std::string> ask(const char* command, const char* prefix = nullptr, int timeout_ms = 1000);

private:
    std::optional<std::string> reply(const char* prefix, int timeout_ms);
    QProcess proc_;
    QString pty_;
};

} // namespace sma::dev::test
