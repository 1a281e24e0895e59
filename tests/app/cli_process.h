#pragma once
// smasense-cli as a child process, for the tests that hold its command line to its contract:
// the exit code (-1: it crashed or did not finish in time), its standard output and error.
#include <QProcess>
#include <QString>
#include <QStringList>

namespace sma::test {

struct CliResult {
    int code = -1;
    QString out, err;
};

inline CliResult runCli(const QStringList& args, int timeout_ms = 120000) {
    QProcess p;
    p.start(QStringLiteral(SMA_CLI_PATH), args);
    const bool finished = p.waitForFinished(timeout_ms);
    return {finished && p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            QString::fromUtf8(p.readAllStandardOutput()), QString::fromUtf8(p.readAllStandardError())};
}

} // namespace sma::test
