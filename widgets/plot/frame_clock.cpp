#include "widgets/plot/frame_clock.h"

#include <algorithm>
#include <cmath>

namespace sma::ui {

namespace {
double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    const std::size_t k = std::min(v.size() - 1, std::size_t(std::ceil(p / 100.0 * double(v.size()))) - (p > 0 ? 1 : 0));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return v[k];
}
} // namespace

FrameClock::FrameClock(QObject* parent, int interval_ms) : QObject(parent) {
    timer_.setInterval(interval_ms);
    timer_.setTimerType(Qt::PreciseTimer);
    connect(&timer_, &QTimer::timeout, this, &FrameClock::onTick);
    clock_.start();
}

void FrameClock::onTick() {
    const qint64 now = clock_.nsecsElapsed();
    const double late = lastTick_ns_ < 0 ? 0.0 : std::max(0.0, (now - lastTick_ns_) / 1e6 - timer_.interval());
    lastTick_ns_ = now;
    emit frame();
    const double cost = (clock_.nsecsElapsed() - now) / 1e6;
    ++frames_;
    if (frameMs_.size() < kKeep) {
        frameMs_.push_back(cost);
        lateMs_.push_back(late);
    } else {
        frameMs_[next_] = cost;
        lateMs_[next_] = late;
        next_ = (next_ + 1) % kKeep;
    }
}

double FrameClock::frameTimePercentile_ms(double p) const { return percentile(frameMs_, p); }
double FrameClock::latencyPercentile_ms(double p) const { return percentile(lateMs_, p); }
double FrameClock::maxLatency_ms() const {
    return lateMs_.empty() ? 0.0 : *std::max_element(lateMs_.begin(), lateMs_.end());
}

void FrameClock::resetStats() {
    frameMs_.clear();
    lateMs_.clear();
    next_ = 0;
    frames_ = 0;
    lastTick_ns_ = -1;
}

} // namespace sma::ui
