#pragma once
// When the self-sensed estimate may no longer steer the heating (issue 23, docs/control.md):
// the normalized innovation squared, averaged over the last 200 samples, above the two-sided
// 95 % chi-square bound (the rule of the session's NIS monitor, app/session/nis_monitor.h:
// the filter is overconfident or the model does not fit), or the ±2 sigma band of the
// displacement (4 delta_sd) wider than the gains' band limit, either for longer than
// unhealthyFor_s. Pure logic on the estimates, on whichever thread runs the loop.
#include <array>
#include <cstddef>
#include <string>

#include "estimators/estimator.h"

namespace sma::ctrl {

class ControlHealth {
public:
    // nisLimit 0: the 95 % chi-square bound of the window (NisMonitor's "high").
    ControlHealth(double bandLimit_mm, double unhealthyFor_s, double nisLimit = 0.0);
    void reset();
    // One estimate; measured: the sample had an R (a time update alone has no innovation).
    // Returns true once the estimate has been unhealthy for longer than allowed.
    bool update(const est::Estimate& e, bool measured);
    bool nisHigh() const;
    double nisMean() const { return count_ ? sum_ / double(count_) : 0.0; }
    double nisLimit() const { return hi_; }  // the window mean above which NIS reads "high"
    // Why it failed, for the event ("NIS high for 2.0 s", "±2σ band 1.4 mm > 1 mm for 2.0 s").
    const std::string& reason() const { return reason_; }

private:
    static constexpr std::size_t kWindow = 200;
    std::array<double, kWindow> ring_{};
    std::size_t next_ = 0, count_ = 0;
    double sum_ = 0.0, hi_;
    double bandLimit_mm_, for_s_;
    double nisSince_ = -1.0, bandSince_ = -1.0;  // when the condition began; < 0: not now
    std::string reason_;
};

} // namespace sma::ctrl
