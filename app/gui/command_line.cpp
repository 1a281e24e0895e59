#include "app/gui/command_line.h"

#include <QCommandLineParser>
#include <QCoreApplication>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "app/gui/main_window.h"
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

std::optional<CommandLine> parseCommandLine(const QStringList& arguments) {
    QCommandLineParser p;
    p.setApplicationDescription(QStringLiteral(
        "SMA SelfSense: estimates the state of a shape-memory-alloy wire actuator from its resistance.\n"
        "Runs on the simulated thesis rig by default."));
    p.addHelpOption();
    p.addVersionOption();
    const QCommandLineOption rig(QStringLiteral("rig"), QStringLiteral("simulated, a rig JSON file, or a recording (.csv) to replay."), QStringLiteral("rig"));
    const QCommandLineOption waveform(QStringLiteral("waveform"), QStringLiteral("Heating waveform: builtin name or file."), QStringLiteral("W"));
    const QCommandLineOption filter(QStringLiteral("filter"), QStringLiteral("Estimator (selfsense, ekf-implicit, ...); with --analyze a comma-separated list."), QStringLiteral("F"));
    const QCommandLineOption qOpt(QStringLiteral("q"), QStringLiteral("Filter process noise, Q = q I."), QStringLiteral("Q"));
    const QCommandLineOption rOpt(QStringLiteral("r"), QStringLiteral("Filter measurement variance, ohm^2."), QStringLiteral("R"));
    const QCommandLineOption params(QStringLiteral("params"), QStringLiteral("The filter's parameter set: builtin or file."), QStringLiteral("P"));
    const QCommandLineOption system(QStringLiteral("system"), QStringLiteral("Bias system: spring or beam."), QStringLiteral("S"));
    const QCommandLineOption sessionDir(QStringLiteral("session-dir"), QStringLiteral("Folder that receives one folder per run."), QStringLiteral("DIR"));
    const QCommandLineOption session(QStringLiteral("session"), QStringLiteral("Restore a saved session file."), QStringLiteral("FILE"));
    const QCommandLineOption port(QStringLiteral("port"), QStringLiteral("DAQ serial port (overrides the rig file)."), QStringLiteral("PATH"));
    const QCommandLineOption psuPort(QStringLiteral("psu-port"), QStringLiteral("SCPI supply port (overrides the rig file)."), QStringLiteral("PATH"));
    const QCommandLineOption analyze(QStringLiteral("analyze"), QStringLiteral("Open a recording in offline analysis and run it."), QStringLiteral("rec.csv"));
    const QCommandLineOption speed(QStringLiteral("speed"), QStringLiteral("Simulated rig: N times real time (replay: x0.1...x100)."), QStringLiteral("N"));
    const QCommandLineOption start(QStringLiteral("start"), QStringLiteral("Start the run at once."));
    const QCommandLineOption shot(QStringLiteral("screenshot"), QStringLiteral("Save the main window as PNG (with --screenshot-at: at that run time, else when the run ends)."), QStringLiteral("FILE.png"));
    const QCommandLineOption shotAt(QStringLiteral("screenshot-at"), QStringLiteral("Run time of the screenshot, seconds."), QStringLiteral("SECONDS"));
    const QCommandLineOption shotView(QStringLiteral("screenshot-view"), QStringLiteral("Bring this view to the front first: plots, phase, hysteresis, waveform, parameters, analysis."), QStringLiteral("VIEW"));
    const QCommandLineOption shotCrop(QStringLiteral("screenshot-crop"), QStringLiteral("Save only the --screenshot-view's dock."));
    const QCommandLineOption quit(QStringLiteral("quit-at-end"), QStringLiteral("Quit when the run has ended and its recording is closed."));
    const QCommandLineOption dark(QStringLiteral("dark"), QStringLiteral("Dark theme."));
    const QCommandLineOption bench(QStringLiteral("benchmark"), QStringLiteral("Headless benchmark: simulated rig at --benchmark-rate with all views, prints frame time and latency as JSON."));
    const QCommandLineOption benchRate(QStringLiteral("benchmark-rate"), QStringLiteral("Sample rate of the benchmark, Hz (default 1000)."), QStringLiteral("HZ"));
    const QCommandLineOption benchSeconds(QStringLiteral("benchmark-seconds"), QStringLiteral("Wall time of the benchmark (default 20)."), QStringLiteral("S"));
    const QCommandLineOption wireH(QStringLiteral("wire-h-scale"), QStringLiteral("Simulated rig: the wire's h is X times the set's."), QStringLiteral("X"));
    const QCommandLineOption wireCv(QStringLiteral("wire-cv-scale"), QStringLiteral("Simulated rig: the wire's Cv is X times the set's."), QStringLiteral("X"));
    const QCommandLineOption wireDT(QStringLiteral("wire-T-shift"), QStringLiteral("Simulated rig: the wire's As, Af, Ms, Mf are C above the set's."), QStringLiteral("C"));
    const QCommandLineOption wireRs(QStringLiteral("wire-r-series"), QStringLiteral("Simulated rig: extra series resistance, ohm."), QStringLiteral("OHM"));
    const QCommandLineOption wireK(QStringLiteral("wire-stiffness-scale"), QStringLiteral("Simulated rig: the bias stiffness is X times the set's."), QStringLiteral("X"));
    // A test seam, not for operators: throw from the event loop at this run time, to pin down
    // that an exception still ends the run at 0 V (tests/app/gui_stop_test.cpp).
    QCommandLineOption throwAt(QStringLiteral("test-throw-at"), QStringLiteral("Tests: throw at this run time."), QStringLiteral("SECONDS"));
    throwAt.setFlags(QCommandLineOption::HiddenFromHelp);
    for (const auto* o : {static_cast<const QCommandLineOption*>(&throwAt), &rig, &waveform, &filter, &qOpt, &rOpt, &params, &system, &sessionDir, &session, &port, &psuPort, &analyze,
                          &speed, &start, &shot, &shotAt, &shotView, &shotCrop, &quit, &dark, &bench, &benchRate, &benchSeconds,
                          &wireH, &wireCv, &wireDT, &wireRs, &wireK})
        p.addOption(*o);
    p.process(arguments);

    CommandLine c;
    c.rig = p.value(rig);
    c.waveform = p.value(waveform);
    c.filter = p.value(filter);
    c.params = p.value(params);
    c.system = p.value(system);
    c.sessionDir = p.value(sessionDir);
    c.sessionFile = p.value(session);
    c.daqPort = p.value(port);
    c.psuPort = p.value(psuPort);
    c.analyze = p.value(analyze);
    c.start = p.isSet(start);
    c.screenshot = p.value(shot);
    c.screenshotView = p.value(shotView);
    c.screenshotCrop = p.isSet(shotCrop);
    c.quitAtEnd = p.isSet(quit);
    c.dark = p.isSet(dark);
    c.benchmark = p.isSet(bench);
    auto number = [&](const QCommandLineOption& o, const char* name, double& out) {
        if (!p.isSet(o)) return true;
        bool ok = false;
        out = p.value(o).toDouble(&ok);
        if (!ok || !std::isfinite(out)) {
            std::fprintf(stderr, "smasense: --%s: '%s' is not a number\n", name, qPrintable(p.value(o)));
            return false;
        }
        return true;
    };
    double s = 1.0;
    if (!number(speed, "speed", s)) return std::nullopt;
    if (p.isSet(speed)) {
        if (!(s > 0)) {
            std::fprintf(stderr, "smasense: --speed must be > 0\n");
            return std::nullopt;
        }
        c.speed = s;
    }
    if (!number(shotAt, "screenshot-at", c.screenshotAt_s)) return std::nullopt;
    if (!number(throwAt, "test-throw-at", c.testThrowAt_s)) return std::nullopt;
    for (auto [opt, name, target] : {std::tuple{&qOpt, "q", &c.q}, std::tuple{&rOpt, "r", &c.r},
                                     std::tuple{&wireH, "wire-h-scale", &c.wireH}, std::tuple{&wireCv, "wire-cv-scale", &c.wireCv},
                                     std::tuple{&wireDT, "wire-T-shift", &c.wireDT}, std::tuple{&wireRs, "wire-r-series", &c.wireRs},
                                     std::tuple{&wireK, "wire-stiffness-scale", &c.wireK}}) {
        double v = 0;
        if (!number(*opt, name, v)) return std::nullopt;
        if (p.isSet(*opt)) *target = v;
    }
    // Names are checked here, so a typo (ekf_implicit) fails at once instead of silently running the default.
    if (!c.filter.isEmpty()) {
        const auto names = est::estimatorNames();
        const QStringList wanted = c.filter.split(QLatin1Char(','), Qt::SkipEmptyParts);
        if (wanted.size() > 1 && c.analyze.isEmpty()) {
            std::fprintf(stderr, "smasense: --filter: a run takes one filter (a comma-separated list only with --analyze)\n");
            return std::nullopt;
        }
        for (const QString& f : wanted)
            if (std::find(names.begin(), names.end(), f.trimmed().toStdString()) == names.end()) {
                std::string all;
                for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
                std::fprintf(stderr, "smasense: --filter: unknown filter '%s' (available: %s)\n", qPrintable(f), all.c_str());
                return std::nullopt;
            }
    }
    const QStringList& views = MainWindow::viewNames();
    if (!c.screenshotView.isEmpty() && !views.contains(c.screenshotView)) {
        std::fprintf(stderr, "smasense: --screenshot-view: unknown view '%s' (available: %s)\n", qPrintable(c.screenshotView),
                     qPrintable(views.join(QStringLiteral(", "))));
        return std::nullopt;
    }
    if (!number(benchRate, "benchmark-rate", c.benchmarkRate_Hz)) return std::nullopt;
    if (!number(benchSeconds, "benchmark-seconds", c.benchmarkSeconds)) return std::nullopt;
    return c;
}

} // namespace sma::gui
