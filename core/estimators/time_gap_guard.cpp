#include "estimators/time_gap_guard.h"

#include <cmath>

namespace sma::est {

namespace {
bool plausible(const Estimate& e) {
    return std::isfinite(e.T_C) && std::abs(e.T_C) <= 1e4 && std::isfinite(e.sigma_MPa) && std::isfinite(e.delta_mm) &&
           std::abs(e.delta_mm) <= 1e4 && std::isfinite(e.xi) && std::isfinite(e.xiS);
}
} // namespace

TimeGapGuard::TimeGapGuard(std::unique_ptr<Estimator> inner) : inner_(std::move(inner)) {}

void TimeGapGuard::reset() {
    inner_->reset();
    started_ = false;
    lastT_ = 0.0;
    gaps_ = 0;
}

const Estimate& TimeGapGuard::step(const Sample& s) {
    if (started_ && isTimeGap(lastT_, s.t_s)) {
        ++gaps_;
        const long long gaps = gaps_;
        reset();
        gaps_ = gaps;
    }
    // A non-finite time has nothing to go from: the next finite one starts afresh.
    started_ = std::isfinite(s.t_s);
    lastT_ = s.t_s;
    if (!started_) {
        estimate_ = Estimate{};
        estimate_.t_s = s.t_s;
        estimate_.diverged = false;
        return estimate_;
    }
    estimate_ = inner_->step(s);
    if (!plausible(estimate_)) estimate_.diverged = true;
    return estimate_;
}

} // namespace sma::est
