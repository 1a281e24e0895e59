#pragma once
// What the filter worker hands back for one rig block: the samples it was fed and the
// estimate after each of them (index-aligned), shared and immutable like the rig's blocks,
// so the GUI thread can draw them without copies or locks.
#include <QMetaType>

#include <cstdint>
#include <memory>
#include <vector>

#include "devices/common/sample_blocks.h"
#include "estimators/estimator.h"

namespace sma::app {

struct EstimateBlock {
    std::vector<dev::RigSample> samples;
    std::vector<est::Estimate> estimates;
    double us_per_step = 0.0;      // mean wall time of step() over this block
    std::uint64_t seqGaps = 0;     // samples missing between device and filter, cumulative
    std::uint64_t steps = 0;       // cumulative
};
using EstimateBlockPtr = std::shared_ptr<const EstimateBlock>;

void registerSessionMetaTypes(); // idempotent; also registers the device types

} // namespace sma::app

Q_DECLARE_METATYPE(sma::app::EstimateBlockPtr)
