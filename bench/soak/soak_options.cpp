#include "bench/soak/soak_options.h"

#include <QCommandLineParser>
#include <QCoreApplication>

#include <cmath>
#include <cstdio>

namespace sma::bench {

std::optional<SoakOptions> parseSoakOptions(const QCoreApplication& app) {
    SoakOptions o;
    QCommandLineParser p;
    p.setApplicationDescription(QStringLiteral(
        "Memory soak of the GUI: the main window (use QT_QPA_PLATFORM=offscreen) on the simulated rig, "
        "accelerated; prints the resident memory every recorded hour and a verdict (exit 0: it held)."));
    p.addHelpOption();
    const QCommandLineOption hours(QStringLiteral("hours"), QStringLiteral("Recorded hours (default 8)."), QStringLiteral("H"));
    const QCommandLineOption speed(QStringLiteral("speed"), QStringLiteral("x real time (default 200)."), QStringLiteral("N"));
    const QCommandLineOption rate(QStringLiteral("rate"), QStringLiteral("Sample rate, Hz (default 100)."), QStringLiteral("HZ"));
    const QCommandLineOption filter(QStringLiteral("filter"), QStringLiteral("Estimator (default: the GUI's, selfsense)."), QStringLiteral("F"));
    const QCommandLineOption dir(QStringLiteral("session-dir"), QStringLiteral("Keep the recording here (default: a temporary folder, removed)."), QStringLiteral("DIR"));
    const QCommandLineOption rss(QStringLiteral("max-rss-mb"), QStringLiteral("Budget for the peak resident memory (default 400)."), QStringLiteral("MB"));
    const QCommandLineOption growth(QStringLiteral("max-growth-mb-per-h"), QStringLiteral("Budget for the growth after hour 1 (default 3)."), QStringLiteral("MB"));
    p.addOptions({hours, speed, rate, filter, dir, rss, growth});
    p.process(app);
    bool ok = true;
    auto number = [&](const QCommandLineOption& opt, double& out) {
        if (!p.isSet(opt)) return;
        bool good = false;
        const double v = p.value(opt).toDouble(&good);
        if (!good || !std::isfinite(v) || v <= 0) {
            std::fprintf(stderr, "smasense-soak: --%s must be a positive number\n", qPrintable(opt.names().front()));
            ok = false;
            return;
        }
        out = v;
    };
    number(hours, o.hours);
    number(speed, o.speed);
    number(rate, o.rate_Hz);
    number(rss, o.maxRss_MB);
    number(growth, o.maxGrowth_MB_per_h);
    o.filter = p.value(filter);
    o.sessionDir = p.value(dir);
    if (!ok) return std::nullopt;
    return o;
}

} // namespace sma::bench
