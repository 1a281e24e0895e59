// smaonboard-bench: the on-board EKFs' figures (issue 22), from simavr, not from a timed test.
//   build/tests/devices/smaonboard-bench [waveform ...]     (default: the three thesis waveforms)
// Per waveform and form: the step's cycles from simavr's cycle counter (pin 13 high while a step
// runs) and the same in ms at 16 MHz, the longest start-to-start gap of two steps (a 100 Hz stream
// on time: 10 ms), samples the board skipped (from its own steps in simulated time) and the gaps the
// host saw (those and frames a starved pty lost), host-watchdog trips, the agreement with the host's filter, the
// deepest stack and static RAM; then avr-size of the firmware (both forms are in the one build).
#include <QCoreApplication>
#include <QProcess>

#include <cstdio>
#include <string>
#include <vector>

#include "support/onboard_run.h"

using sma::dev::SerialDaqConfig;

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    std::vector<std::string> waves;
    for (int i = 1; i < argc; ++i) waves.emplace_back(argv[i]);
    if (waves.empty()) waves = {"thesis-full", "thesis-partial", "thesis-decaying"};
    const char* names[] = {"ekf-explicit", "ekf-aug"};
    std::printf("%-16s %-13s %8s %10s %10s %9s %9s %6s %7s %5s %11s %10s %7s %8s %7s\n", "waveform", "form", "steps",
                "mean_cyc", "max_cyc", "mean_ms", "max_ms", "gap_ms", "skipped", "gaps", "wdt_trips", "rmse_mm", "max_mm",
                "max_at_s", "stack_B");
    int bad = 0;
    for (const auto& w : waves) {
        const auto rs = sma::dev::test::runOnboard(w, {SerialDaqConfig::Onboard::EkfExplicit,
                                                       SerialDaqConfig::Onboard::EkfAug});
        for (std::size_t i = 0; i < rs.size(); ++i) {
            const auto& r = rs[i];
            if (!r.ran) {
                std::printf("%-16s %-13s did not run: %s\n", w.c_str(), names[i], r.error.c_str());
                ++bad;
                continue;
            }
            std::printf("%-16s %-13s %8llu %10.0f %10llu %9.3f %9.3f %6.2f %7lld %5llu %11d %10.5f %7.5f %8.2f %7u\n", w.c_str(),
                        names[i], r.steps, r.stepCyclesMean, r.stepCyclesMax, r.stepCyclesMean / 16e3,
                        r.stepCyclesMax / 16e3, r.stepGapCyclesMax / 16e3, r.boardSkipped,
                        (unsigned long long)(r.samplesLost + r.framesMissed), r.watchdogFaults, r.deltaRmse_mm,
                        r.deltaMax_mm, r.deltaMaxAt_s, r.stackPeak);
        }
        if (!rs.empty() && rs[0].ran) std::printf("static RAM (.data + .bss): %u bytes\n", rs[0].staticRam);
    }
#ifdef SMA_FIRMWARE_ELF
    QProcess size;
    size.start(QStringLiteral("avr-size"), {QStringLiteral("-C"), QStringLiteral("--mcu=atmega328p"),
                                            QStringLiteral(SMA_FIRMWARE_ELF)});
    size.waitForFinished(10000);
    std::printf("%s", size.readAllStandardOutput().constData());
#endif
    return bad == 0 ? 0 : 1;
}
