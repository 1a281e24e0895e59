#include "app/gui/benchmark_run.h"

#include <QApplication>
#include <QFile>
#include <QTimer>

#include <cstdio>

#include "app/gui/main_window.h"
#include "waveform/waveform.h"

namespace sma::gui {

double residentMemory_MB() {
    QFile f(QStringLiteral("/proc/self/status"));
    if (!f.open(QIODevice::ReadOnly)) return 0;
    for (const QByteArray& line : f.readAll().split('\n'))
        if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ').front().toDouble() / 1024.0;
    return 0;
}

BenchmarkRun::BenchmarkRun(MainWindow* window, const CommandLine& options) : QObject(window), window_(window), options_(options) {}

void BenchmarkRun::begin() {
    app::SessionSettings s = window_->session()->settings();
    QStringList problems;
    if (auto cur = window_->collectSettings(&problems)) s = *cur;
    s.rig.kind = app::RigChoice::Kind::Simulated;
    s.rig.rateHz = options_.benchmarkRate_Hz;
    s.rig.speed = options_.speed.value_or(1.0);
    const double simSeconds = options_.benchmarkSeconds * s.rig.speed + 10.0;
    // A slow sine through the whole transformation range, long enough for the wall time.
    s.waveform = Waveform::fromJson(json::parse(
        "{\"type\":\"sine\",\"name\":\"benchmark\",\"offset_V\":4,\"amplitude_V\":3,\"frequency_Hz\":0.05,"
        "\"duration_s\":" + std::to_string(simSeconds) + ",\"Vmax_V\":9}"));
    if (!options_.sessionDir.isEmpty()) s.sessionDir = options_.sessionDir.toStdString();
    window_->applySettings(s);
    window_->showView(QStringLiteral("phase"));
    QTimer::singleShot(200, this, [this] {
        const QString err = window_->startRun();
        if (!err.isEmpty()) {
            std::fprintf(stderr, "smasense --benchmark: %s\n", qPrintable(err));
            QApplication::exit(1);
            return;
        }
        // Measure after the start-up transient.
        QTimer::singleShot(2000, this, [this] { window_->frameClock()->resetStats(); });
        auto* mem = new QTimer(this);
        connect(mem, &QTimer::timeout, this, [this] { peakRss_MB_ = std::max(peakRss_MB_, residentMemory_MB()); });
        mem->start(500);
        QTimer::singleShot(int(options_.benchmarkSeconds * 1000), this, &BenchmarkRun::report);
    });
}

void BenchmarkRun::report() {
    const ui::FrameClock* c = window_->frameClock();
    const auto& st = window_->session()->stats();
    peakRss_MB_ = std::max(peakRss_MB_, residentMemory_MB());
    const double p99 = c->frameTimePercentile_ms(99), lat99 = c->latencyPercentile_ms(99), latMax = c->maxLatency_ms();
    // Real time: the drawing targets (frame p99 < 33 ms, event-loop latency p99 < 50 ms).
    // Accelerated (the 8-hour memory run): what counts is that nothing is lost and memory
    // stays bounded; frames then carry hundreds of samples each and are reported only.
    const bool realTime = options_.speed.value_or(1.0) <= 1.0;
    const bool ok = (!realTime || (p99 < 33.0 && lat99 < 50.0)) && st.seqGaps == 0 && st.framesMissed == 0 &&
                    peakRss_MB_ < 400.0;
    std::printf("{\"rate_Hz\":%g,\"speed\":%g,\"wall_s\":%g,\"sim_s\":%.1f,\"frames\":%lld,\"frame_p50_ms\":%.2f,"
                "\"frame_p99_ms\":%.2f,\"latency_p99_ms\":%.2f,\"latency_max_ms\":%.2f,\"samples\":%llu,"
                "\"filtered\":%llu,\"lost\":%llu,\"filter_us_per_step\":%.2f,\"rss_peak_MB\":%.1f,\"ok\":%s}\n",
                options_.benchmarkRate_Hz, options_.speed.value_or(1.0), options_.benchmarkSeconds, window_->session()->waveformTime_s(),
                c->frames(), c->frameTimePercentile_ms(50), p99, lat99, latMax,
                static_cast<unsigned long long>(st.samples), static_cast<unsigned long long>(st.filtered),
                static_cast<unsigned long long>(st.seqGaps + st.framesMissed), st.us_per_step, peakRss_MB_,
                ok ? "true" : "false");
    std::fflush(stdout);
    window_->session()->stop();
    QTimer::singleShot(3000, this, [ok] { QApplication::exit(ok ? 0 : 1); });
}

} // namespace sma::gui
