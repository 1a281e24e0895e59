#pragma once
// "--filter onboard" (issue 22): the DAQ board runs the thesis EKF itself (devices/firmware,
// PROTOCOL.md "On-board estimate") and the host only records and displays its estimate. This
// Estimator hands on the estimate each rig sample carries (RigSample::onboard); the filter worker
// feeds it the sample before step(). A sample without the board's estimate (none running, or its
// E frame lost) holds the last one, marked Skipped.
#include <string>
#include <vector>

#include "devices/common/sample_blocks.h"
#include "estimators/estimator.h"

namespace sma::app {

inline constexpr const char* kOnboardFilter = "onboard";

// The filter names a session accepts: the host's estimators and "onboard".
std::vector<std::string> sessionFilterNames();

class OnboardEstimator final : public est::Estimator {
public:
    OnboardEstimator(const MaterialParams& params, SystemKind system);
    std::string name() const override { return kOnboardFilter; }
    void reset() override;
    void feed(const dev::OnboardEstimate& o) { next_ = o; }
    const est::Estimate& step(const est::Sample& s) override;

private:
    SmaModel model_;  // for the displacement's sd from the board's P_sigma
    dev::OnboardEstimate next_;
    est::Estimate estimate_;
};

} // namespace sma::app
