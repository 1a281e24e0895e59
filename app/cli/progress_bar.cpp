#include "cli/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace sma::cli {

ProgressBar::ProgressBar(std::string label, bool withEta)
    : label_(std::move(label)), on_(::isatty(STDERR_FILENO) == 1), eta_(withEta) {}

std::string clockText(double seconds) {
    const long long s = std::llround(std::max(0.0, seconds));
    char buf[32];
    if (s >= 3600) std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
    else std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
    return buf;
}

void ProgressBar::update(double fraction, const std::string& detail) {
    if (!on_) return;
    const double f = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
    const int width = 30;
    std::string bar(static_cast<std::size_t>(f * width + 0.5), '#');
    bar.resize(width, '-');
    std::string pct = std::to_string(static_cast<int>(f * 100));
    pct.insert(0, 3 - std::min<std::size_t>(3, pct.size()), ' ');
    std::cerr << "\r  " << label_ << " [" << bar << "] " << pct << " %  " << detail;
    if (eta_) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        std::cerr << "  " << clockText(elapsed) << " elapsed";
        if (f >= 0.02 && f < 1) std::cerr << ", ETA " << clockText(elapsed * (1 - f) / f);
    }
    std::cerr << "   " << std::flush;
    drawn_ = true;
}

void ProgressBar::finish() {
    if (on_ && drawn_) std::cerr << "\n";
    drawn_ = false;
}

} // namespace sma::cli
