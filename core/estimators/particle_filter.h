#pragma once
// "pf": a bootstrap particle filter over the unknowns selfsense learns - the heat-transfer and
// heat-capacity scales, the common transformation-temperature shift, the series resistance and
// the bias stiffness (theta = [ln a_h, ln a_c, dTtr, R_s, ln s_K], priors from the set's
// "uncertainty") - with each particle a whole wire (the plant model of chapter 3 under its
// theta, started from the set's known initial state). Every sample moves each particle through
// the heat balance and weighs it by N(R_meas; R(particle), P_Rs + r) (R_s Rao-Blackwellised: a
// Kalman filter per particle, below); when the effective sample size
// falls below half, the particles are resampled (systematic). The Liu-West move of theta (shrink
// to the mean by a, jitter with (1 - a^2) x the weighted covariance) is there but off by default
// (shrink, below): the particles' states are their theta's histories. The estimate is the weighted mean of the
// particles' displacements; the band their weighted spread plus a model-error floor.
// Deterministic (a fixed seed, re-seeded by reset()); no allocation per step.
#include <cstdint>
#include <random>
#include <vector>

#include "estimators/estimator.h"

namespace sma::est {

struct ParticleFilterOptions {
    // Measured on the constant chain, thesis-full and -partial, matched, h0.9, cv0.9, T+5, seeds
    // 21-22 (pooled RMSE against the truth): 256 particles 0.030 mm, 512 0.020 mm. Against the
    // Bayes oracle on thesis-full (smasense-bench BM_ParticleFilterAccuracy; matched and h x 0.9,
    // seeds 1-2, pooled RMSE): 1024 1.50x the oracle's, 2048 1.18x (1.06-1.31x per case), 4096
    // 1.12x at twice the cost (docs/decisions.md, entry 38); held out, 2048 missed (seeds 3-4 1.32x,
    // 5-6 1.19x) and 4096 did not (1.12x, 1.15x), 8192 no better (1.15x over seeds 1-6; entry 57).
    // The cost is linear in it.
    int particles = 4096;
    double substep_s = 5e-3;   // RK4 sub-step of the particles' heat balance (1 ms: the same figures, 3.6x the cost)
    // Liu-West a; 1 = no rejuvenation. A particle's state (T, stress, phase memory) is the history
    // of its own theta, so a jittered theta no longer belongs to it: with a = 0.98 (or 0.9, or T
    // noise on top) the filter settled on h x 1.13, dTtr -3.9 °C on the matched plant, 0.05-0.16 mm
    // RMSE at 256-2048 particles, against 0.0087 mm without it at 1024.
    double shrink = 1.0;
    double qT = 0.0;           // °C^2/s: random walk of each particle's T (heat-balance model error)
    double essResample = 0.5;  // resample when ESS < this x particles
    double deltaFloor_mm = 0.005;  // model-error floor of the band, in quadrature
    std::uint64_t seed = 1;
};

class ParticleFilter final : public Estimator {
public:
    static constexpr int kTheta = 5;
    ParticleFilter(const SmaModel& model, const EstimatorSettings& settings, const ParticleFilterOptions& o = {});
    std::string name() const override { return "pf"; }
    void reset() override;
    const Estimate& step(const Sample& s) override;
    std::vector<std::string> parameterNames() const override {
        return {"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale"};
    }
    double effectiveSampleSize() const { return ess_; }

private:
    using Theta = Eigen::Matrix<double, kTheta, 1>;
    struct Particle {
        WireState s;
        ModelAdjust a;
        Theta theta;
        double delta0 = 0;   // displacementAbs at the initial stress under this stiffness
        double R = 0, delta = 0;  // R: at the terminals with R_s at rsMean
        // R_s enters R additively, so given the rest of theta its posterior is Gaussian: each
        // particle carries it as a scalar Kalman filter (Rao-Blackwellised). Sampled instead, the
        // first samples at rest (sd 0.05 ohm against a 0.3 ohm prior) would leave a handful of
        // particles, and with them a handful of h, Cv and dTtr values nothing had yet tested.
        double rsMean = 0, rsVar = 0;
    };
    static ModelAdjust adjustOf(const Theta& th);
    void advance(Particle& p, double dt, double V0, double V1) const;
    void substep(Particle& p, double h, double Va, double Vb) const;
    void observe(Particle& p) const;
    void resample();
    const Estimate& publish(const Sample& s);

    SmaModel model_;
    EstimatorSettings settings_;
    ParticleFilterOptions opt_;
    Theta priorSd_;
    std::vector<Particle> particles_, spare_;
    std::vector<double> logW_, w_;
    std::mt19937_64 rng_;
    Estimate estimate_;
    double lastT_ = 0, lastV_ = 0, ess_ = 0;
    bool started_ = false;
};

} // namespace sma::est
