// smasense: the operator's GUI. Options: see command_line.h (or smasense --help).
#include <QApplication>

#include "app/gui/benchmark_run.h"
#include "app/gui/command_line.h"
#include "app/gui/main_window.h"
#include "app/gui/scripted_run.h"

int main(int argc, char** argv) {
    QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("SMA SelfSense"));
    QApplication::setApplicationName(QStringLiteral("smasense"));
    QApplication::setApplicationVersion(QStringLiteral(SMA_APP_VERSION));

    const auto options = sma::gui::parseCommandLine(app);
    if (!options) return 2;
    sma::gui::MainWindow window;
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
