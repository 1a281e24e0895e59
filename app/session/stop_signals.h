#pragma once
// SIGINT, SIGTERM and SIGHUP as ordinary Qt signals, so a stop request from the shell, a
// service manager or a closed terminal takes the same path as the Stop button: the handler
// only writes the signal number into a self-pipe (write() is async-signal-safe) and a
// QSocketNotifier hands it to the event loop, where the session can put the heating output to
// 0 V and close its recording with the stop event and the 0 V row.
//
// Dispositions on install():
//  * SIGINT and SIGTERM are always taken, whatever the process inherited. A shell that starts a
//    program with `&` outside job control (a script, `sh -c`) sets SIGINT to ignored; honouring
//    that would leave `kill -INT` - and Ctrl-C after the operator brings the run to the
//    foreground - unable to stop the heating.
//  * SIGHUP is taken unless it was inherited as ignored: `nohup smasense ...` is the operator
//    asking for the run to outlive the terminal (it then ends at the end of its waveform, at
//    0 V, as every run does).
// One instance per process at a time; the destructor restores the previous dispositions.
#include <QObject>
#include <QSocketNotifier>

#include <csignal>
#include <memory>

namespace sma::app {

class StopSignals : public QObject {
    Q_OBJECT
public:
    explicit StopSignals(QObject* parent = nullptr);
    ~StopSignals() override;

    // Installs the handlers (see above); false with errno set if the pipe cannot be made.
    bool install();
    // SIGHUP is handled (false: it was inherited as ignored and stays so).
    bool handlesHangup() const { return hup_; }
    static const char* name(int sig); // "SIGINT", "SIGTERM", "SIGHUP"

signals:
    void received(int sig, int count); // count: 1 for the first stop signal, 2 for the next, ...

private:
    std::unique_ptr<QSocketNotifier> notifier_;
    struct sigaction oldInt_{}, oldTerm_{}, oldHup_{};
    bool installed_ = false;
    bool hup_ = false;
    int count_ = 0;
};

} // namespace sma::app
