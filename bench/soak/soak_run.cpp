#include "bench/soak/soak_run.h"

#include <QApplication>
#include <QTimer>

#include <cmath>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstdio>
#include <string>

#include "app/gui/benchmark_run.h"
#include "app/gui/live_data.h"
#include "app/gui/main_window.h"
#include "waveform/waveform.h"

namespace sma::bench {

namespace {
// Bytes the program holds from malloc (arena blocks in use + mmapped blocks): next to RSS it
// tells growth that is allocations from growth that is fragmentation. NaN off glibc.
double heapInUse_MB() {
#if defined(__GLIBC__)
    const struct mallinfo2 m = mallinfo2();
    return double(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
#else
    return NAN;
#endif
}
} // namespace

double growthAfterFirstHour_MB_per_h(const std::vector<double>& hourly_MB) {
    if (hourly_MB.size() < 3) return NAN;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t h = 1; h < hourly_MB.size(); ++h) {
        const double x = double(h), y = hourly_MB[h];
        n += 1;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

SoakRun::SoakRun(gui::MainWindow* window, const SoakOptions& options, const QString& sessionDir)
    : QObject(window), w_(window), o_(options), dir_(sessionDir) {}

void SoakRun::begin() {
    app::SessionSettings s = w_->session()->settings();
    if (auto cur = w_->collectSettings()) s = *cur;
    s.rig.kind = app::RigChoice::Kind::Simulated;
    s.rig.rateHz = o_.rate_Hz;
    s.rig.speed = o_.speed;
    if (!o_.filter.isEmpty()) s.filter.name = o_.filter.toStdString();
    // A slow sine through the whole transformation range (as `smasense --benchmark`), a
    // minute longer than the soak so the run is still streaming at the last hour.
    const double duration_s = o_.hours * 3600.0 + 60.0;
    s.waveform = Waveform::fromJson(json::parse(
        "{\"type\":\"sine\",\"name\":\"soak\",\"offset_V\":4,\"amplitude_V\":3,\"frequency_Hz\":0.05,"
        "\"duration_s\":" + std::to_string(duration_s) + ",\"Vmax_V\":9}"));
    s.sessionDir = dir_.toStdString();
    w_->applySettings(s);
    w_->showView(QStringLiteral("phase"));
    connect(w_->session(), &app::SessionController::finished, this, [this](bool, const QString& reason) {
        if (!done_) fail(QStringLiteral("the session ended early: ") + reason);
    });
    QTimer::singleShot(200, this, [this] {
        const QString err = w_->startRun();
        if (!err.isEmpty()) {
            fail(err);
            return;
        }
        std::printf("smasense-soak: %s at %g Hz, x%g, %g recorded hours, recording in %s\n",
                    w_->session()->settings().filter.name.c_str(), o_.rate_Hz, o_.speed, o_.hours,
                    qPrintable(dir_));
        std::printf("%5s %9s %8s %8s %10s %10s %9s %12s\n", "hour", "sim_s", "rss_MB", "heap_MB", "samples", "filtered",
                    "backlog", "table_rows");
        printHour(0);
        auto* timer = new QTimer(this);
        connect(timer, &QTimer::timeout, this, &SoakRun::poll);
        timer->start(200);
    });
}

void SoakRun::poll() {
    if (done_) return;
    peak_MB_ = std::max(peak_MB_, gui::residentMemory_MB());
    const double t = w_->session()->waveformTime_s();
    while (nextHour_ <= int(std::ceil(o_.hours)) && t >= std::min(double(nextHour_), o_.hours) * 3600.0)
        printHour(nextHour_++);
    if (t >= o_.hours * 3600.0) finish();
}

void SoakRun::printHour(int hour) {
    const double rss = gui::residentMemory_MB();
    peak_MB_ = std::max(peak_MB_, rss);
    hourly_MB_.push_back(rss);
    const auto& st = w_->session()->stats();
    // Samples the filter has not stepped yet wait in its queue: memory that a lagging filter
    // (a busy machine) adds on top of the views.
    const auto backlog = st.samples > st.filtered ? st.samples - st.filtered : 0;
    const auto rows = w_->data()->measured().size() + w_->data()->estimates().size();
    std::printf("%5d %9.0f %8.1f %8.1f %10llu %10llu %9llu %12zu\n", hour, w_->session()->waveformTime_s(), rss,
                heapInUse_MB(),
                static_cast<unsigned long long>(st.samples), static_cast<unsigned long long>(st.filtered),
                static_cast<unsigned long long>(backlog), rows);
    std::fflush(stdout);
}

void SoakRun::finish() {
    done_ = true;
    const double growth = growthAfterFirstHour_MB_per_h(hourly_MB_);
    const auto& st = w_->session()->stats();
    const bool lost = st.seqGaps + st.framesMissed > 0;
    const bool ok = peak_MB_ <= o_.maxRss_MB && (std::isnan(growth) || growth <= o_.maxGrowth_MB_per_h) && !lost;
    std::printf("verdict: peak %.1f MB (budget %.0f), growth after hour 1 %.2f MB/h (budget %.1f), "
                "%llu lost: %s\n",
                peak_MB_, o_.maxRss_MB, growth, o_.maxGrowth_MB_per_h,
                static_cast<unsigned long long>(st.seqGaps + st.framesMissed), ok ? "OK" : "FAILED");
    // A filter slower than x speed queues the rig's blocks in memory (unbounded: nothing is
    // dropped); that growth is the machine's, not the views', so the verdict says so.
    const auto backlog = st.samples > st.filtered ? st.samples - st.filtered : 0;
    if (double(backlog) > 10.0 * o_.rate_Hz * o_.speed)
        std::printf("note: the filter fell %llu samples (%.0f s recorded) behind the rig: its queue is part of the "
                    "RSS above; on a busy machine use a lower --speed or a cheaper --filter\n",
                    static_cast<unsigned long long>(backlog), double(backlog) / o_.rate_Hz);
    std::printf("{\"hours\":%g,\"speed\":%g,\"rate_Hz\":%g,\"rss_peak_MB\":%.1f,\"growth_MB_per_h\":%.2f,"
                "\"samples\":%llu,\"filtered\":%llu,\"backlog\":%llu,\"lost\":%llu,\"ok\":%s}\n",
                o_.hours, o_.speed, o_.rate_Hz, peak_MB_, growth, static_cast<unsigned long long>(st.samples),
                static_cast<unsigned long long>(st.filtered), static_cast<unsigned long long>(backlog),
                static_cast<unsigned long long>(st.seqGaps + st.framesMissed), ok ? "true" : "false");
    std::fflush(stdout);
    // Stop at 0 V and let the recording close before quitting (or give up after 60 s).
    connect(w_->session(), &app::SessionController::finished, this, [ok] { QApplication::exit(ok ? 0 : 1); });
    QTimer::singleShot(60000, this, [ok] { QApplication::exit(ok ? 0 : 1); });
    w_->session()->stop();
}

void SoakRun::fail(const QString& why) {
    done_ = true;
    std::fprintf(stderr, "smasense-soak: %s\n", qPrintable(why));
    QApplication::exit(2);
}

} // namespace sma::bench
