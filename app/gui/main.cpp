// smasense: the operator's GUI. Options: see command_line.h (or smasense --help).
#include <QApplication>

#include <cstdio>
#include <string>
#include <vector>

#include "app/gui/benchmark_run.h"
#include "app/gui/command_line.h"
#include "app/gui/main_window.h"
#include "app/gui/scripted_run.h"
#include "app/gui/stop_on_signal.h"
#include "app/session/guarded_application.h"
#include "app_version.h"

namespace {
// --help and --version need no window system (they work over SSH or in a script).
bool wantsTextOnly(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const QByteArray a(argv[i]);
        if (a == "-h" || a == "--help" || a == "--help-all" || a == "-v" || a == "--version" || a == "-?") return true;
    }
    return false;
}
void identify() {
    QCoreApplication::setOrganizationName(QStringLiteral("SMA SelfSense"));
    QCoreApplication::setApplicationName(QStringLiteral("smasense"));
    QCoreApplication::setApplicationVersion(QStringLiteral(SMA_APP_VERSION));
}

} // namespace

int main(int argc0, char** argv0) {
    std::vector<std::string> args = sma::gui::joinSessionOption(argc0, argv0);
    std::vector<char*> argvJoined;
    for (auto& a : args) argvJoined.push_back(a.data());
    argvJoined.push_back(nullptr);
    int argc = int(args.size());
    char** argv = argvJoined.data();
    if (wantsTextOnly(argc, argv)) {
        QCoreApplication app(argc, argv);
        identify();
        return sma::gui::parseCommandLine(app) ? 0 : 2; // process() prints and exits
    }
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
    sma::app::GuardedApplication<QApplication> app(argc, argv);
    identify();

    const auto options = sma::gui::parseCommandLine(app);
    if (!options) return 2;
    sma::gui::MainWindow window;
    // Signals and exceptions stop the run at 0 V before the program ends (stop_on_signal.h).
    auto* guard = new sma::gui::StopOnSignal(&window);
    if (!guard->install()) std::perror("smasense: signal pipe (SIGINT/SIGTERM/SIGHUP will end the program unguarded)");
    app.onException([guard](const std::string& what) { guard->onException(what); });
    if (options->benchmark) {
        auto* bench = new sma::gui::BenchmarkRun(&window, *options);
        window.show();
        bench->begin();
        return app.exec();
    }
    auto* script = new sma::gui::ScriptedRun(&window, *options);
    if (!script->apply()) return 1;
    window.show();
    script->begin();
    return app.exec();
}
