#pragma once
// A Q(Core)Application whose event delivery catches what a slot or an event handler throws.
// Qt does not support exceptions crossing its event loop (they end the program through
// std::terminate, past every destructor), so the heating output would keep its last
// set-point. Here the exception is caught where Qt delivers the event and handed to
// onException() - the owner emergency-stops the session (every output to 0 V, the recording
// closed with its stop event and 0 V row) and ends the program with a non-zero status.
// A second exception while the first is being handled is only reported on stderr.
#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include <QCoreApplication>

namespace sma::app {

template <class Base>
class GuardedApplication : public Base {
public:
    GuardedApplication(int& argc, char** argv) : Base(argc, argv) {}

    void onException(std::function<void(const std::string& what)> handler) { handler_ = std::move(handler); }
    bool hadException() const { return had_; }

    bool notify(QObject* receiver, QEvent* event) override {
        try {
            return Base::notify(receiver, event);
        } catch (const std::exception& e) {
            handle(e.what());
        } catch (...) {
            handle("unknown exception");
        }
        return false;
    }

private:
    void handle(const std::string& what) {
        const bool first = !had_;
        had_ = true;
        if (!first || !handler_) {
            std::fprintf(stderr, "%s: uncaught exception: %s\n", qPrintable(QCoreApplication::applicationName()),
                         what.c_str());
            if (!handler_) QCoreApplication::exit(3);
            return;
        }
        try {
            handler_(what);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "uncaught exception while stopping: %s\n", e.what());
            QCoreApplication::exit(3);
        }
    }

    std::function<void(const std::string&)> handler_;
    bool had_ = false;
};

} // namespace sma::app
