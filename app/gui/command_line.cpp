#include "app/gui/command_line.h"

#include <QCommandLineParser>
#include <QCoreApplication>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "app/gui/main_window.h"
#include "app/session/onboard_estimator.h"
#include "app/session/session_options.h"
#include "estimators/estimator.h"

namespace sma::gui {

std::optional<CommandLine> parseCommandLine(const QCoreApplication& app) { return parseCommandLine(app.arguments()); }

std::vector<std::string> joinSessionOption(int argc, char** argv) {
    std::vector<std::string> out;
    for (int i = 0; i < argc; ++i) {
        const std::string a(argv[i]);
        if ((a == "--session" || a == "-session") && i + 1 < argc) out.push_back("--session=" + std::string(argv[++i]));
        else out.push_back(a);
    }
    return out;
}

// --name as a finite number into out (untouched when absent); false, with a message, when it is not one.
bool readNumber(const QCommandLineParser& p, const char* name, double& out) {
    const QString o = QString::fromLatin1(name);
    if (!p.isSet(o)) return true;
    bool ok = false;
    out = p.value(o).toDouble(&ok);
    if (!ok || !std::isfinite(out)) {
        std::fprintf(stderr, "smasense: --%s: '%s' is not a number\n", name, qPrintable(p.value(o)));
        return false;
    }
    return true;
}

// The numeric options: speed (> 0), the screenshot time, the test seam, q, r and the wire-*.
bool readNumbers(const QCommandLineParser& p, CommandLine& c) {
    auto number = [&p](const char* name, double& out) { return readNumber(p, name, out); };
    double s = 1.0;
    if (!number("speed", s)) return false;
    if (p.isSet(QStringLiteral("speed"))) {
        if (!(s > 0)) {
            std::fprintf(stderr, "smasense: --speed must be > 0\n");
            return false;
        }
        c.speed = s;
    }
    if (!number("screenshot-at", c.screenshotAt_s)) return false;
    if (!number("test-throw-at", c.testThrowAt_s)) return false;
    for (auto [name, target] : {std::pair{"q", &c.q}, std::pair{"r", &c.r}, std::pair{"wire-h-scale", &c.wireH},
                                std::pair{"wire-cv-scale", &c.wireCv}, std::pair{"wire-T-shift", &c.wireDT},
                                std::pair{"wire-r-series", &c.wireRs}, std::pair{"wire-stiffness-scale", &c.wireK}}) {
        double v = 0;
        if (!number(name, v)) return false;
        if (p.isSet(QString::fromLatin1(name))) *target = v;
    }
    return true;
}

// Names are checked here, so a typo (ekf_implicit) fails at once instead of silently running the default.
bool filterNamesKnown(const CommandLine& c) {
    if (!c.filter.isEmpty()) {
        const auto names = app::sessionFilterNames();
        const QStringList wanted = c.filter.split(QLatin1Char(','), Qt::SkipEmptyParts);
        if (wanted.size() > 1 && c.analyze.isEmpty()) {
            std::fprintf(stderr, "smasense: --filter: a run takes one filter (a comma-separated list only with --analyze)\n");
            return false;
        }
        for (const QString& f : wanted)
            if (std::find(names.begin(), names.end(), f.trimmed().toStdString()) == names.end()) {
                std::string all;
                for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
                std::fprintf(stderr, "smasense: --filter: unknown filter '%s' (available: %s)\n", qPrintable(f), all.c_str());
                return false;
            }
    }
    return true;
}

// --control displacement [--setpoint W] [--feedback F] [--gains FILE], worded as smasense-cli run's;
// the set-point may come from a restored session, so it is checked when the settings are applied.
bool readControl(const QCommandLineParser& p, CommandLine& c) {
    c.setpoint = p.value(QStringLiteral("setpoint"));
    c.feedback = p.value(QStringLiteral("feedback"));
    c.gains = p.value(QStringLiteral("gains"));
    if (!p.isSet(QStringLiteral("control"))) {
        for (const char* o : {"setpoint", "feedback", "gains"})
            if (p.isSet(QString::fromLatin1(o))) {
                std::fprintf(stderr, "smasense: --%s needs --control displacement\n", o);
                return false;
            }
        return true;
    }
    if (p.value(QStringLiteral("control")) != QLatin1String("displacement")) {
        std::fprintf(stderr, "smasense: --control must be \"displacement\", got \"%s\"\n", qPrintable(p.value(QStringLiteral("control"))));
        return false;
    }
    if (c.rig.endsWith(QLatin1String(".csv")) || !c.analyze.isEmpty()) {
        std::fprintf(stderr, "smasense: --control needs a rig, not a replayed or analysed recording\n");
        return false;
    }
    c.control = true;
    return true;
}

std::optional<CommandLine> parseCommandLine(const QStringList& arguments) {
    QCommandLineParser p;
    p.setApplicationDescription(QStringLiteral(
        "SMA SelfSense: estimates the state of a shape-memory-alloy wire actuator from its resistance.\n"
        "Runs on the simulated thesis rig by default."));
    p.addHelpOption();
    p.addVersionOption();
    // The session options (rig, waveform, filter, params, system, q, r, ports, speed, wire-*)
    // come from the table smasense-cli run is built from too.
    for (const app::SessionOption& o : app::kSessionOptions) {
        if (!o.gui) continue;
        QString help = QString::fromUtf8(o.help); // as the CLI words it (it may begin with a filter name)
        if (o.guiNote) help += QStringLiteral("; ") + QString::fromUtf8(o.guiNote);
        p.addOption(QCommandLineOption(QString::fromLatin1(o.name), help + QLatin1Char('.'), QString::fromUtf8(o.valueName)));
    }
    const QCommandLineOption sessionDir(QStringLiteral("session-dir"), QStringLiteral("Folder that receives one folder per run."), QStringLiteral("DIR"));
    const QCommandLineOption session(QStringLiteral("session"), QStringLiteral("Restore a saved session file."), QStringLiteral("FILE"));
    const QCommandLineOption analyze(QStringLiteral("analyze"), QStringLiteral("Open a recording in offline analysis and run it."), QStringLiteral("rec.csv"));
    const QCommandLineOption start(QStringLiteral("start"), QStringLiteral("Start the run at once."));
    const QCommandLineOption shot(QStringLiteral("screenshot"), QStringLiteral("Save the main window as PNG (with --screenshot-at: at that run time, else when the run ends)."), QStringLiteral("FILE.png"));
    const QCommandLineOption shotAt(QStringLiteral("screenshot-at"), QStringLiteral("Run time of the screenshot, seconds."), QStringLiteral("SECONDS"));
    const QCommandLineOption shotView(QStringLiteral("screenshot-view"), QStringLiteral("Bring this view to the front first: plots, phase, hysteresis, waveform, parameters, analysis, rig, filter, replay, control."), QStringLiteral("VIEW"));
    const QCommandLineOption shotCrop(QStringLiteral("screenshot-crop"), QStringLiteral("Save only the --screenshot-view's dock."));
    const QCommandLineOption quit(QStringLiteral("quit-at-end"), QStringLiteral("Quit when the run has ended and its recording is closed."));
    const QCommandLineOption dark(QStringLiteral("dark"), QStringLiteral("Dark theme."));
    const QCommandLineOption bench(QStringLiteral("benchmark"), QStringLiteral("Headless benchmark: simulated rig at --benchmark-rate with all views, prints frame time and latency as JSON."));
    const QCommandLineOption benchRate(QStringLiteral("benchmark-rate"), QStringLiteral("Sample rate of the benchmark, Hz (default 1000)."), QStringLiteral("HZ"));
    const QCommandLineOption benchSeconds(QStringLiteral("benchmark-seconds"), QStringLiteral("Wall time of the benchmark (default 20)."), QStringLiteral("S"));
    // A test seam, not for operators: throw from the event loop at this run time, to pin down
    // that an exception still ends the run at 0 V (tests/app/gui_stop_test.cpp).
    QCommandLineOption throwAt(QStringLiteral("test-throw-at"), QStringLiteral("Tests: throw at this run time."), QStringLiteral("SECONDS"));
    throwAt.setFlags(QCommandLineOption::HiddenFromHelp);
    for (const auto* o : {static_cast<const QCommandLineOption*>(&throwAt), &sessionDir, &session, &analyze, &start, &shot,
                          &shotAt, &shotView, &shotCrop, &quit, &dark, &bench, &benchRate, &benchSeconds})
        p.addOption(*o);
    p.process(arguments);

    CommandLine c;
    c.rig = p.value(QStringLiteral("rig"));
    c.waveform = p.value(QStringLiteral("waveform"));
    c.filter = p.value(QStringLiteral("filter"));
    c.params = p.value(QStringLiteral("params"));
    c.system = p.value(QStringLiteral("system"));
    c.sessionDir = p.value(sessionDir);
    c.sessionFile = p.value(session);
    c.daqPort = p.value(QStringLiteral("port"));
    c.psuPort = p.value(QStringLiteral("psu-port"));
    c.analyze = p.value(analyze);
    c.start = p.isSet(start);
    c.screenshot = p.value(shot);
    c.screenshotView = p.value(shotView);
    c.screenshotCrop = p.isSet(shotCrop);
    c.quitAtEnd = p.isSet(quit);
    c.dark = p.isSet(dark);
    c.benchmark = p.isSet(bench);
    if (!readNumbers(p, c) || !filterNamesKnown(c) || !readControl(p, c)) return std::nullopt;
    const QStringList& views = MainWindow::viewNames();
    if (!c.screenshotView.isEmpty() && !views.contains(c.screenshotView)) {
        std::fprintf(stderr, "smasense: --screenshot-view: unknown view '%s' (available: %s)\n", qPrintable(c.screenshotView),
                     qPrintable(views.join(QStringLiteral(", "))));
        return std::nullopt;
    }
    if (!readNumber(p, "benchmark-rate", c.benchmarkRate_Hz)) return std::nullopt;
    if (!readNumber(p, "benchmark-seconds", c.benchmarkSeconds)) return std::nullopt;
    return c;
}

} // namespace sma::gui
