#pragma once
// What flows from the devices to the app: blocks of samples, shared and
// immutable, so one block can go to the plot, the filter and the recorder
// across threads without copies or locks.
#include <QMetaType>

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "devices/protocol/link_stats.h"

namespace sma::dev {

inline constexpr int kDaqChannels = 3; // 0 = V_T/2, 1 = V_SMA/2, 2 = laser V_out

// One DAQ sample before conditioning.
struct RawSample {
    std::uint64_t seq = 0;  // device sample number (unwrapped), gaps = lost samples
    double t_s = 0.0;       // device clock, seconds (unwrapped)
    std::array<double, kDaqChannels> counts{}; // ADC counts; fractional for an unquantized simulation
    double outputFraction = 0.0;               // drive output applied at this sample, 0..1 of full scale
    int adcAverages = 1; // conversions averaged into each count (> 1: the mean, to 0.1 count; PROTOCOL.md)
};

struct RawSampleBlock {
    std::vector<RawSample> samples;
    proto::LinkStats link; // cumulative link counters when the block was cut
};
using RawBlockPtr = std::shared_ptr<const RawSampleBlock>;

// One conditioned rig sample (thesis 4.1, 4.2, 7.4). Column names follow the recordings.
struct RigSample {
    std::uint64_t seq = 0;
    double t_s = 0.0;          // seconds since streaming started (device clock)
    double V_cmd_V = 0.0;      // voltage commanded across wire + R0 at this sample
    double V_T_V = 0.0;        // measured voltage across wire + R0
    double V_sma_V = 0.0;      // measured voltage across the wire
    double R_meas_ohm = 0.0;   // (4.2); NaN when the current is too small to tell
    double R_var_ohm2 = std::numeric_limits<double>::quiet_NaN(); // its variance when the rig knows its noise
    double delta_meas_mm = 0.0; // (4.1)
    double T_est_C = 0.0;      // the rig's own conservative wire-temperature estimate (safety only)
    // Time into the heating program the rig plays (LiveRig::playProgram) when this sample was
    // taken; NaN when the rig plays none.
    double program_t_s = std::numeric_limits<double>::quiet_NaN();
};

struct RigSampleBlock {
    std::vector<RigSample> samples;
    proto::LinkStats link;
};
using RigBlockPtr = std::shared_ptr<const RigSampleBlock>;

void registerDeviceMetaTypes(); // for queued connections; idempotent

} // namespace sma::dev

Q_DECLARE_METATYPE(sma::dev::RawBlockPtr)
Q_DECLARE_METATYPE(sma::dev::RigBlockPtr)
Q_DECLARE_METATYPE(sma::dev::proto::LinkStats)
