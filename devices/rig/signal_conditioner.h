#pragma once
// Raw DAQ counts → rig quantities, the thesis signal chain:
//   V = counts · V_ref / full scale · divider          (÷2 dividers, 7.4)
//   R_SMA = V_SMA / (V_T − V_SMA) · R0                 (4.2)
//   δ = gain · (V_out − V0)                            (4.1, gain 25 mm/V)
// and the inverse, used by the simulated rig and replay to make counts.
#include <array>

#include "devices/common/sample_blocks.h"
#include "devices/rig/rig_config.h"

namespace sma::dev {

class SignalConditioner {
public:
    explicit SignalConditioner(const ConditioningConfig& c) : c_(c) {}

    // Fills V_T, V_SMA, R (NaN when the current is below minCurrent_A) and δ.
    // The laser zero is taken from the first samples when so configured.
    RigSample condition(const RawSample& raw);
    void restartLaserZero(); // a new run zeroes the laser again
    bool laserZeroed() const { return zeroCount_ >= c_.laserZeroSamples || !c_.laserZeroAtStart; }
    double laserV0_V() const { return c_.laserZeroAtStart ? v0_ : c_.laserV0_V; }

    double volts(double counts, double divider) const {
        return counts * c_.adcReference_V / c_.adcFullScale_counts * divider;
    }
    double counts(double volts, double divider) const {
        return volts / divider * c_.adcFullScale_counts / c_.adcReference_V;
    }
    double resistance(double V_T, double V_sma) const; // (4.2)
    // var(R) of one reading by first-order propagation through (4.2), with the channel noise and
    // the quantisation (LSB^2/12) of each divider reading; NaN when the noise is unknown or R is.
    double resistanceVariance(double V_T, double V_sma) const;
    const ConditioningConfig& config() const { return c_; }

private:
    ConditioningConfig c_;
    double v0_ = 0.0;
    double zeroSum_ = 0.0;
    int zeroCount_ = 0;
};

} // namespace sma::dev
