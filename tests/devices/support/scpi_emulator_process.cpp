#include "scpi_emulator_process.h"

#include <QElapsedTimer>
#include <QFileInfo>

#include <cstdio>

namespace sma::dev::test {

bool ScpiEmulatorProcess::available(QString* whyNot) {
#ifdef SMA_SCPI_EMULATOR
    if (QFileInfo::exists(QStringLiteral(SMA_SCPI_EMULATOR))) return true;
    *whyNot = QStringLiteral("SCPI emulator not built: %1").arg(QStringLiteral(SMA_SCPI_EMULATOR));
#else
    *whyNot = QStringLiteral("built without tools/scpi_emulator");
#endif
    return false;
}

ScpiEmulatorProcess::ScpiEmulatorProcess(const QStringList& args) {
#ifdef SMA_SCPI_EMULATOR
    proc_.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    proc_.start(QStringLiteral(SMA_SCPI_EMULATOR), args);
    if (!proc_.waitForStarted(3000)) return;
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 3000 && !proc_.canReadLine()) proc_.waitForReadyRead(50);
    const QByteArray line = proc_.readLine();
    if (line.startsWith("PTY ")) pty_ = QString::fromLatin1(line.mid(4)).trimmed();
#else
    (void)args;
#endif
}

ScpiEmulatorProcess::~ScpiEmulatorProcess() { kill(); }

void ScpiEmulatorProcess::kill() {
    if (proc_.state() == QProcess::NotRunning) return;
    proc_.kill();
    proc_.waitForFinished(3000);
}

std::optional<EmulatedSupplyState> ScpiEmulatorProcess::state(int timeout_ms) {
    proc_.write("state?\n");
    proc_.waitForBytesWritten(1000);
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < timeout_ms) {
        while (proc_.canReadLine()) {
            const QByteArray line = proc_.readLine();
            if (!line.startsWith("STATE ")) continue;
            EmulatedSupplyState s;
            int out = 0, ocp = 0, tripped = 0;
            if (std::sscanf(line.constData() + 6, "%lf %lf %d %d %d", &s.volt, &s.curr, &out, &ocp, &tripped) == 5) {
                s.out = out, s.ocp = ocp, s.tripped = tripped;
                return s;
            }
        }
        proc_.waitForReadyRead(20);
    }
    return std::nullopt;
}

} // namespace sma::dev::test
