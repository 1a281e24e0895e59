// smasense-soak: the GUI's memory over a long accelerated run (issue 20, item 6). Run it with
// QT_QPA_PLATFORM=offscreen; `smasense-soak --help` for the options. A benchmark, not a test:
// 8 recorded hours at x200 take about 2.5 minutes of wall time on a quiet machine.
#include <QApplication>
#include <QDir>
#include <QTemporaryDir>

#include <cstdio>

#include "app/gui/main_window.h"
#include "app/session/guarded_application.h"
#include "bench/soak/soak_options.h"
#include "bench/soak/soak_run.h"

int main(int argc, char** argv) {
    sma::app::GuardedApplication<QApplication> app(argc, argv);
    QCoreApplication::setOrganizationName(QStringLiteral("SMA SelfSense"));
    QCoreApplication::setApplicationName(QStringLiteral("smasense-soak"));
    const auto options = sma::bench::parseSoakOptions(app);
    if (!options) return 2;
    // The recording of 8 hours at 100 Hz is about 1 GB: a temporary folder unless kept.
    QTemporaryDir temp;
    const QString dir = options->sessionDir.isEmpty() ? temp.path() : options->sessionDir;
    if (options->sessionDir.isEmpty() && !temp.isValid()) {
        std::fprintf(stderr, "smasense-soak: cannot create a temporary folder\n");
        return 2;
    }
    // Its own preferences file: the user's window settings neither steer nor receive the soak.
    sma::gui::MainWindow window(QDir(temp.isValid() ? temp.path() : dir).filePath(QStringLiteral("soak.ini")));
    window.show();
    auto* soak = new sma::bench::SoakRun(&window, *options, dir);
    soak->begin();
    return app.exec();
}
