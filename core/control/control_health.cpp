#include "control/control_health.h"

#include <cmath>
#include <sstream>

namespace sma::ctrl {

ControlHealth::ControlHealth(double bandLimit_mm, double unhealthyFor_s, double nisLimit)
    : bandLimit_mm_(bandLimit_mm), for_s_(unhealthyFor_s) {
    // Wilson-Hilferty upper 95 % quantile of chi-square(N) / N, as NisMonitor.
    const double a = 2.0 / (9.0 * double(kWindow));
    hi_ = nisLimit > 0 ? nisLimit : std::pow(1.0 - a + 1.96 * std::sqrt(a), 3);
}

void ControlHealth::reset() {
    next_ = count_ = 0;
    sum_ = 0.0;
    nisSince_ = bandSince_ = -1.0;
    reason_.clear();
}

bool ControlHealth::nisHigh() const { return count_ >= kWindow / 2 && sum_ / double(count_) > hi_; }

bool ControlHealth::update(const est::Estimate& e, bool measured) {
    if (measured && e.nis > 0 && std::isfinite(e.nis)) {
        if (count_ == kWindow) sum_ -= ring_[next_];
        else ++count_;
        ring_[next_] = e.nis;
        sum_ += e.nis;
        next_ = (next_ + 1) % kWindow;
    }
    const double band = 4.0 * e.delta_sd_mm;
    const bool wide = !std::isfinite(band) || band > bandLimit_mm_ || e.diverged;
    const bool high = nisHigh();
    if (high && nisSince_ < 0) nisSince_ = e.t_s;
    if (!high) nisSince_ = -1.0;
    if (wide && bandSince_ < 0) bandSince_ = e.t_s;
    if (!wide) bandSince_ = -1.0;
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os.precision(3);
    if (nisSince_ >= 0 && e.t_s - nisSince_ > for_s_) {
        os << "NIS high (window mean " << nisMean() << " > " << hi_ << ") for " << e.t_s - nisSince_ << " s";
        reason_ = os.str();
        return true;
    }
    if (bandSince_ >= 0 && e.t_s - bandSince_ > for_s_) {
        os << "±2σ band " << band << " mm wider than " << bandLimit_mm_ << " mm for " << e.t_s - bandSince_ << " s";
        reason_ = os.str();
        return true;
    }
    return false;
}

} // namespace sma::ctrl
