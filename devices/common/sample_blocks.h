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

// The simulated plant's state at a sample (the simulated rig only): what the sensors would
// show without noise, so a simulated-rig recording can be scored against the truth. Column
// names as `smasense-cli simulate` writes them (T_true_C, sigma_true_MPa, xi_true, xiS_true,
// R_true_ohm, delta_true_mm).
struct PlantTruth {
    double T_C = std::numeric_limits<double>::quiet_NaN();
    double sigma_MPa = std::numeric_limits<double>::quiet_NaN();
    double xi = std::numeric_limits<double>::quiet_NaN();
    double xiS = std::numeric_limits<double>::quiet_NaN();
    double R_ohm = std::numeric_limits<double>::quiet_NaN();
    double delta_mm = std::numeric_limits<double>::quiet_NaN();
    bool known() const { return T_C == T_C; }
};

// The estimate the DAQ board computed itself for a sample (the on-board EKF, PROTOCOL.md
// "On-board estimate"); NaN when the board runs none or its E frame was lost. Recorded as
// delta_onboard_mm, T_onboard_C, sigma_onboard_MPa, onboard_step_us.
struct OnboardEstimate {
    double T_C = std::numeric_limits<double>::quiet_NaN();
    double sigma_MPa = std::numeric_limits<double>::quiet_NaN();
    double delta_mm = std::numeric_limits<double>::quiet_NaN();
    double P_T = std::numeric_limits<double>::quiet_NaN();      // °C²
    double P_sigma = std::numeric_limits<double>::quiet_NaN();  // MPa²
    double alpha1 = std::numeric_limits<double>::quiet_NaN();   // the 4-state form only
    double alpha2 = std::numeric_limits<double>::quiet_NaN();
    double step_us = std::numeric_limits<double>::quiet_NaN();  // the step's time on the board
    int zone = 0;
    bool diverged = false;
    bool known() const { return T_C == T_C; }
};

// One DAQ sample before conditioning.
struct RawSample {
    std::uint64_t seq = 0;  // device sample number (unwrapped), gaps = lost samples
    double t_s = 0.0;       // device clock, seconds (unwrapped)
    std::array<double, kDaqChannels> counts{}; // ADC counts; fractional for an unquantized simulation
    double outputFraction = 0.0;               // drive output applied at this sample, 0..1 of full scale
    PlantTruth truth;                          // the simulated rig only; unknown (NaN) otherwise
    int adcAverages = 1; // conversions averaged into each count (> 1: the mean, to 0.1 count; PROTOCOL.md)
    OnboardEstimate onboard;                   // the board's own estimate, if it runs one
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
    // Closed-loop displacement control (LiveRig::playControl; NaN when the rig plays none): the
    // set-point, the controller's voltage across the wire at this sample (the block's last one
    // is applied) and ctrl::ControlMode as a number (docs/recording-format.md).
    double delta_ref_mm = std::numeric_limits<double>::quiet_NaN();
    double u_ctrl_V = std::numeric_limits<double>::quiet_NaN();
    double ctrl_mode = std::numeric_limits<double>::quiet_NaN();
    PlantTruth truth;          // the simulated rig's plant state; unknown (NaN) on real hardware
    OnboardEstimate onboard;   // the DAQ board's own estimate (NaN: none)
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
