#pragma once
// Runs tools/scpi_emulator (a SCPI supply on a pty) for the SCPI driver tests.
#include <QProcess>
#include <QString>
#include <QStringList>

#include <optional>

namespace sma::dev::test {

struct EmulatedSupplyState {
    double volt = 0, curr = 0;
    bool out = false, ocp = false, tripped = false;
};

class ScpiEmulatorProcess {
public:
    static bool available(QString* whyNot);
    explicit ScpiEmulatorProcess(const QStringList& args = {});
    ~ScpiEmulatorProcess();
    bool started() const { return !pty_.isEmpty(); }
    const QString& pty() const { return pty_; }
    std::optional<EmulatedSupplyState> state(int timeout_ms = 1000);
    void kill();

private:
    QProcess proc_;
    QString pty_;
};

} // namespace sma::dev::test
