#include "app/session/stop_signals.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

namespace sma::app {

namespace {
int gPipe[2] = {-1, -1};

void onSignal(int sig) {
    const int saved = errno; // a handler must leave errno as it found it
    const char c = char(sig);
    [[maybe_unused]] ssize_t n = ::write(gPipe[1], &c, 1);
    errno = saved;
}

void take(int sig, struct sigaction* old) {
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(sig, &sa, old);
}
} // namespace

StopSignals::StopSignals(QObject* parent) : QObject(parent) {}

StopSignals::~StopSignals() {
    if (!installed_) return;
    ::sigaction(SIGINT, &oldInt_, nullptr);
    ::sigaction(SIGTERM, &oldTerm_, nullptr);
    if (hup_) ::sigaction(SIGHUP, &oldHup_, nullptr);
    notifier_.reset();
    ::close(gPipe[0]);
    ::close(gPipe[1]);
    gPipe[0] = gPipe[1] = -1;
}

const char* StopSignals::name(int sig) {
    switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    }
    return "signal";
}

bool StopSignals::install() {
    if (installed_) return true;
    if (::pipe2(gPipe, O_CLOEXEC | O_NONBLOCK) != 0) return false;
    installed_ = true;
    notifier_ = std::make_unique<QSocketNotifier>(gPipe[0], QSocketNotifier::Read);
    connect(notifier_.get(), &QSocketNotifier::activated, this, [this] {
        char c;
        while (::read(gPipe[0], &c, 1) == 1) emit received(int(c), ++count_);
    });
    take(SIGINT, &oldInt_);
    take(SIGTERM, &oldTerm_);
    struct sigaction cur {};
    ::sigaction(SIGHUP, nullptr, &cur);
    hup_ = cur.sa_handler != SIG_IGN;
    if (hup_) take(SIGHUP, &oldHup_);
    return true;
}

} // namespace sma::app
