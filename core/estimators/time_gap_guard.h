#pragma once
// Every estimator makeEstimator() builds is wrapped in a TimeGapGuard, so no recording and no
// live stream can make one step take unbounded time or report a runaway as a result:
//  * a time step outside (0, kMaxTimeStep_s] - a jump forward of more than 10 s, a step back, a
//    non-finite time - is a gap. Over a gap nothing is known about the input, so the guard
//    restarts the estimator: reset() (its initial state and covariance, as at the start of a
//    run) and the sample after the gap is its first. Integrating the model across the gap
//    instead would take sub-steps in proportion to its length (a row 1e7 s later: hours) and
//    give a state nobody measured. gaps() counts them; offline callers warn with it;
//  * a zero step (a repeated time, as the closing 0 V row of a recording has) is no gap: no
//    time passes, the estimator does its measurement update only;
//  * an estimate with a non-finite or impossible value (|T| > 1e4 °C, |delta| > 1e4 mm) is
//    flagged diverged, so `openloop` cannot report 7e247 mm with diverged: false.
#include <memory>

#include "estimators/estimator.h"

namespace sma::est {

inline constexpr double kMaxTimeStep_s = 10.0;

// True when the step from t0 to t1 is a gap (see above).
inline bool isTimeGap(double t0, double t1) {
    const double dt = t1 - t0;
    return !(dt >= 0.0 && dt <= kMaxTimeStep_s);
}

class TimeGapGuard : public Estimator {
public:
    explicit TimeGapGuard(std::unique_ptr<Estimator> inner);
    std::string name() const override { return inner_->name(); }
    void reset() override;
    const Estimate& step(const Sample& s) override;
    // The smoother handles the gaps of the whole record itself (its segments).
    void prepare(const EstimationInput& in) override { inner_->prepare(in); }
    void setWorkerThreads(std::size_t n) override { inner_->setWorkerThreads(n); }
    std::vector<std::string> parameterNames() const override { return inner_->parameterNames(); }
    const kf::FilterDiagnostics& diagnostics() const override { return inner_->diagnostics(); }

    long long gaps() const { return gaps_; }
    const Estimator& inner() const { return *inner_; }

private:
    std::unique_ptr<Estimator> inner_;
    Estimate estimate_;
    bool started_ = false;
    double lastT_ = 0.0;
    long long gaps_ = 0;
};

} // namespace sma::est
