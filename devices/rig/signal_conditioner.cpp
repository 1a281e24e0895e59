#include "devices/rig/signal_conditioner.h"

#include <cmath>
#include <limits>

namespace sma::dev {

double adcReadingVariance_counts2(double noiseSd_counts, int n) {
    const double s2 = noiseSd_counts * noiseSd_counts;
    if (n <= 1) return s2 + 1.0 / 12.0;
    // B: mean square of the rounding bias. The bias is minus the sawtooth y - round(y),
    // Σ (-1)^(k+1) sin(2πky)/(πk), smoothed by the noise (each harmonic × exp(-2π²k²s²)); its
    // mean square over the step is the sum below (Parseval): 1/12 without noise. Cut after 2000
    // terms it misses at most 1/(2π²·2000) = 2.5e-5 counts², and only for noise below ~0.001 count.
    constexpr double pi = 3.14159265358979323846;
    double B = 1.0 / 12.0;
    if (s2 > 0.0) {
        B = 0.0;
        for (int k = 1; k <= 2000; ++k) {
            const double term = std::exp(-4.0 * pi * pi * k * k * s2) / (2.0 * pi * pi * k * k);
            B += term;
            if (term < 1e-15) break; // with 0.01 count of noise after ~90 terms; with 1 count after one
        }
    }
    const double tenths = 0.1 * 0.1 / 12.0; // reported to 0.1 count
    return (s2 + 1.0 / 12.0) / n + (1.0 - 1.0 / n) * B + tenths;
}

SignalConditioner::SignalConditioner(const ConditioningConfig& c) : c_(c) {}

double SignalConditioner::readingVariance_V2(double divider, int adcAverages) const {
    const double lsb = c_.adcReference_V / c_.adcFullScale_counts * divider; // one count, wire-side volts
    return adcReadingVariance_counts2(c_.channelNoise_V / lsb, adcAverages) * lsb * lsb;
}

double SignalConditioner::resistance(double V_T, double V_sma) const {
    const double current_A = (V_T - V_sma) / c_.R0_ohm; // the same current flows through R0 and the wire
    if (!(current_A >= c_.minCurrent_A)) return std::numeric_limits<double>::quiet_NaN();
    if (!(counts(V_sma, c_.dividerVsma) >= c_.minReadingCounts - 1e-9)) return std::numeric_limits<double>::quiet_NaN();
    return V_sma / (V_T - V_sma) * c_.R0_ohm;
}

double SignalConditioner::resistanceVariance(double V_T, double V_sma, int adcAverages) const {
    if (!std::isfinite(c_.channelNoise_V) || !std::isfinite(resistance(V_T, V_sma)))
        return std::numeric_limits<double>::quiet_NaN();
    // R = R0 Vs / (VT - Vs): dR/dVs = R0 VT / (VT - Vs)^2, dR/dVT = -R0 Vs / (VT - Vs)^2.
    const double d = V_T - V_sma;
    const double gS = c_.R0_ohm * V_T / (d * d), gT = -c_.R0_ohm * V_sma / (d * d);
    return gS * gS * readingVariance_V2(c_.dividerVsma, adcAverages) +
           gT * gT * readingVariance_V2(c_.dividerVT, adcAverages);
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
    s.R_var_ohm2 = resistanceVariance(s.V_T_V, s.V_sma_V, raw.adcAverages);
    if (std::isfinite(s.R_var_ohm2) && std::sqrt(s.R_var_ohm2) > c_.maxRelativeSdR * std::abs(s.R_meas_ohm)) {
        s.R_meas_ohm = std::numeric_limits<double>::quiet_NaN(); // too uncertain to be a measurement
        s.R_var_ohm2 = std::numeric_limits<double>::quiet_NaN();
    }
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
