#include "devices/rig/signal_conditioner.h"

#include <cmath>
#include <limits>

namespace sma::dev {

double SignalConditioner::resistance(double V_T, double V_sma) const {
    const double current_A = (V_T - V_sma) / c_.R0_ohm; // the same current flows through R0 and the wire
    if (!(current_A >= c_.minCurrent_A)) return std::numeric_limits<double>::quiet_NaN();
    return V_sma / (V_T - V_sma) * c_.R0_ohm;
}

void SignalConditioner::restartLaserZero() {
    zeroSum_ = 0.0;
    zeroCount_ = 0;
    v0_ = 0.0;
}

RigSample SignalConditioner::condition(const RawSample& raw) {
    RigSample s;
    s.seq = raw.seq;
    s.t_s = raw.t_s;
    s.V_T_V = volts(raw.counts[0], c_.dividerVT);
    s.V_sma_V = volts(raw.counts[1], c_.dividerVsma);
    s.R_meas_ohm = resistance(s.V_T_V, s.V_sma_V);
    const double vOut = volts(raw.counts[2], 1.0);
    double v0 = c_.laserV0_V;
    if (c_.laserZeroAtStart) {
        // V0 of (4.1) is the sensor voltage at the initial position: average the
        // first samples so one noisy sample does not offset the whole run.
        if (zeroCount_ < c_.laserZeroSamples) {
            zeroSum_ += vOut;
            ++zeroCount_;
            v0_ = zeroSum_ / zeroCount_;
        }
        v0 = v0_;
    }
    s.delta_meas_mm = c_.laserGain_mm_per_V * (vOut - v0);
    return s;
}

} // namespace sma::dev
