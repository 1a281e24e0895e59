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

// The mean square error, in counts², of one channel's reading against its input: n conversions
// of a 10-bit ADC that rounds, each with its own Gaussian noise of sd noiseSd_counts, averaged
// (n > 1: reported to 0.1 count, fw_oversample.h). Over an input whose position between two
// ADC steps is unknown (uniform):
//   (noise² + 1/12) / n  +  (1 - 1/n) · B(noise)  [+ 0.1²/12 for the reported tenths]
// B is the mean square of the rounding bias E[round(x + e)] - x, which the n conversions share
// and so cannot average away: B = Σ_k exp(-4π²k²noise²) / (2π²k²), 1/12 without noise (then the
// mean of n identical codes is as coarse as one), < 2 % of that from 0.3 counts of noise on (the
// noise dithers the steps). One conversion (n = 1) is noise² + 1/12.
double adcReadingVariance_counts2(double noiseSd_counts, int n);

class SignalConditioner {
public:
    explicit SignalConditioner(const ConditioningConfig& c);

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
    // the quantisation of each divider reading (adcReadingVariance_counts2: LSB²/12 for a single
    // conversion, less for the mean of adcAverages dithered ones); NaN when the noise is unknown or R is.
    double resistanceVariance(double V_T, double V_sma, int adcAverages = 1) const;
    const ConditioningConfig& config() const { return c_; }

private:
    double readingVariance_V2(double divider, int adcAverages) const;

    ConditioningConfig c_;
    double v0_ = 0.0;
    double zeroSum_ = 0.0;
    int zeroCount_ = 0;
};

} // namespace sma::dev
