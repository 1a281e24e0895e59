#include "simavr_board.h"

#include <QElapsedTimer>
#include <QFileInfo>

namespace sma::dev::test {

bool SimavrBoard::available(QString* whyNot) {
#if defined(SMA_FIRMWARE_ELF) && defined(SMA_SIMAVR_HOST)
    if (!QFileInfo::exists(QStringLiteral(SMA_FIRMWARE_ELF))) {
        *whyNot = QStringLiteral("firmware ELF not built: %1").arg(QStringLiteral(SMA_FIRMWARE_ELF));
        return false;
    }
    if (!QFileInfo::exists(QStringLiteral(SMA_SIMAVR_HOST))) {
        *whyNot = QStringLiteral("simavr host not built: %1").arg(QStringLiteral(SMA_SIMAVR_HOST));
        return false;
    }
    return true;
#else
    *whyNot = QStringLiteral("built without the firmware or simavr (apt-get install gcc-avr avr-libc "
                             "arduino-core-avr simavr libsimavr-dev)");
    return false;
#endif
}

SimavrBoard::SimavrBoard(const QStringList& extraArgs) {
#if defined(SMA_FIRMWARE_ELF) && defined(SMA_SIMAVR_HOST)
    proc_.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    // SMA_SIMAVR_ELF (environment): another firmware build in place of this tree's, e.g. an older
    // one against the current with smaonboard-bench (docs/decisions.md 66).
    const QByteArray other = qgetenv("SMA_SIMAVR_ELF");
    const QString elf = other.isEmpty() ? QStringLiteral(SMA_FIRMWARE_ELF) : QString::fromLocal8Bit(other);
    proc_.start(QStringLiteral(SMA_SIMAVR_HOST), QStringList{QStringLiteral("--elf"), elf} + extraArgs);
    if (!proc_.waitForStarted(3000)) return;
    // simavr prints its own lines first; ours starts with "PTY ".
    if (auto line = reply("PTY ", 5000)) pty_ = QString::fromStdString(*line).trimmed();
#else
    (void)extraArgs;
#endif
}

SimavrBoard::~SimavrBoard() { kill(); }

void SimavrBoard::kill() {
    if (proc_.state() == QProcess::NotRunning) return;
    proc_.kill();
    proc_.waitForFinished(3000);
}

std::optional<std::string> SimavrBoard::reply(const char* prefix, int timeout_ms) {
    QElapsedTimer t;
    t.start();
    const std::string want(prefix);
    while (t.elapsed() < timeout_ms) {
        while (proc_.canReadLine()) {
            const std::string line = proc_.readLine().toStdString();
            if (line.rfind(want, 0) == 0) return line.substr(want.size());
        }
        if (proc_.state() == QProcess::NotRunning) return std::nullopt;
        proc_.waitForReadyRead(50);
    }
    return std::nullopt;
}

void SimavrBoard::setAdc(int channel, int millivolts) {
    proc_.write(QStringLiteral("adc %1 %2\n").arg(channel).arg(millivolts).toLatin1());
    proc_.waitForBytesWritten(1000);
}

void SimavrBoard::setAdcSequence(int channel, const std::vector<int>& millivolts) {
    QString line = QStringLiteral("adcseq %1").arg(channel);
    for (int mv : millivolts) line += QStringLiteral(" %1").arg(mv);
    proc_.write((line + QLatin1Char('\n')).toLatin1());
    proc_.waitForBytesWritten(1000);
}

std::optional<std::pair<int, bool>> SimavrBoard::duty(int timeout_ms) {
    proc_.write("duty?\n");
    proc_.waitForBytesWritten(1000);
    auto r = reply("duty ", timeout_ms);
    if (!r) return std::nullopt;
    int ocr = 0, connected = 0;
    if (std::sscanf(r->c_str(), "%d %d", &ocr, &connected) != 2) return std::nullopt;
    return std::make_pair(ocr, connected != 0);
}

std::optional<std::string> SimavrBoard::ask(const char* command, const char* prefix, int timeout_ms) {
    proc_.write((QString::fromLatin1(command) + QLatin1Char('\n')).toLatin1());
    proc_.waitForBytesWritten(1000);
    if (!prefix) return std::string();
    return reply(prefix, timeout_ms);
}

std::optional<double> SimavrBoard::simTime_s(int timeout_ms) {
    proc_.write("time?\n");
    proc_.waitForBytesWritten(1000);
    auto r = reply("time ", timeout_ms);
    if (!r) return std::nullopt;
    return std::stod(*r);
}

} // namespace sma::dev::test
