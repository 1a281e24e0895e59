#pragma once
// "pf": a particle filter over the unknowns selfsense learns - the heat-transfer and
// heat-capacity scales, the common transformation-temperature shift, the series resistance and
// the bias stiffness (theta = [ln a_h, ln a_c, dTtr, R_s, ln s_K], priors from the set's
// "uncertainty") - with each particle a whole wire (the plant model of chapter 3 under its
// theta, started from the set's known initial state). Every sample moves each particle through
// the heat balance and weighs it by N(R_meas; R(particle), P_Rs + r) (R_s Rao-Blackwellised: a
// Kalman filter per particle, below). The estimate is the weighted mean of the particles'
// displacements; the band their weighted spread plus a model-error floor.
//
// theta is static and a particle's state is its theta's history, so a filter that only
// resamples is an importance sampler over its first cloud: the record shrinks the prior
// ~1e4-fold in volume (the exact posterior's sd, bayes-oracle: h 2 %, dTtr 0.2-0.3 °C), far
// below the spacing of any affordable prior draw. So it rejuvenates by resample-move
// (Gilks & Berzuini 2001; Chopin 2002's iterated batch importance sampling): when the effective
// sample size falls below half and the re-run budget allows, the particles are resampled
// (systematic) and each takes Metropolis-Hastings steps on theta whose target is the exact
// posterior given every sample so far - a proposed theta re-runs the wire from the first sample
// (with R_s integrated out: the product of its Kalman filter's predictive densities). The
// posterior is left invariant, so the cloud stays a sample of it while it spreads over it.
// Deterministic (a fixed seed, re-seeded by reset()). Keeps the samples it has filtered for the
// re-runs: prepare() reserves them for a recording; fed live, the history grows by amortised
// doubling (the only allocation in step()).
#include <cstdint>
#include <random>
#include <vector>

#include "estimators/estimator.h"

namespace sma::est {

struct ParticleFilterOptions {
    // With the move below, chosen on thesis-full, matched and h x 0.9, seeds 1-4 against the Bayes
    // oracle, each case the RMS over filter seeds 1-2 (smasense-bench BM_ParticleFilterAccuracy;
    // docs/decisions.md, entry 62): given R_s and the stiffness as the oracle is, 0.99x its RMSE
    // pooled (held out, seeds 5-8: 1.02x, every case within 1.1x); 2048 with moveBudget 3 and 512
    // with 12 were no better. Without the move 4096 ended on about one prior draw (entry 62). As
    // shipped, R_s and the stiffness unknown, against the oracle that learns them too
    // (bayes-oracle --unknowns 5): 0.98x / 1.00x pooled, 0.93-1.05x per case (entry 64).
    int particles = 1024;
    double substep_s = 5e-3;   // RK4 sub-step of the particles' heat balance (1 ms: the same figures, 3.6x the cost)
    double essResample = 0.5;  // resample (and move) when ESS < this x particles
    // Metropolis-Hastings steps per move; 0 turns the move off (then resampling only copies).
    int moveSteps = 1;
    // Re-run cost allowed, in particle-samples per particle-sample filtered: a move at sample k
    // costs moveSteps x k per particle, and is taken only while the re-runs so far stay within
    // moveBudget x the samples filtered. So the cost per sample is at most (1 + moveBudget) x the
    // filter's, and the moves come at times growing by about moveBudget / (moveBudget - moveSteps).
    double moveBudget = 6.0;
    // Random-walk proposal theta' = theta + moveScale L z, L the Cholesky factor of the weighted
    // cloud's covariance over the sampled components (h, Cv, dTtr, stiffness).
    double moveScale = 1.0;
    double deltaFloor_mm = 0.005;  // model-error floor of the band, in quadrature
    std::uint64_t seed = 1;
};

class ParticleFilter final : public Estimator {
public:
    static constexpr int kTheta = 5;
    ParticleFilter(const SmaModel& model, const EstimatorSettings& settings, const ParticleFilterOptions& o = {});
    std::string name() const override { return "pf"; }
    void reset() override;
    void prepare(const EstimationInput& in) override;
    const Estimate& step(const Sample& s) override;
    std::vector<std::string> parameterNames() const override {
        return {"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale"};
    }
    double effectiveSampleSize() const { return ess_; }
    // Moves taken, their proposals accepted (all particles, all steps), and the re-run cost so
    // far in samples per particle.
    long long moves() const { return moves_; }
    double acceptance() const { return proposed_ > 0 ? double(accepted_) / double(proposed_) : 0.0; }
    double rerunSamples() const { return rerun_; }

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
        double logLik = 0;   // log p(R_0..k | theta without R_s): the move's target with the prior
    };
    static ModelAdjust adjustOf(const Theta& th);
    void start(Particle& p) const;
    void advance(Particle& p, double dt, double V0, double V1) const;
    void substep(Particle& p, double h, double Va, double Vb) const;
    void observe(Particle& p) const;
    double measure(Particle& p, const Sample& s) const;
    void rerun(Particle& p) const;
    double logPrior(const Theta& th) const;
    bool moveAffordable() const;
    void resampleAndMove();
    void move(const Eigen::Matrix<double, kTheta, kTheta>& L);
    const Estimate& publish(const Sample& s);

    SmaModel model_;
    EstimatorSettings settings_;
    ParticleFilterOptions opt_;
    Theta priorSd_;
    std::vector<Particle> particles_, spare_;
    std::vector<double> logW_, w_;
    std::vector<Sample> history_;
    std::mt19937_64 rng_;
    Estimate estimate_;
    double lastT_ = 0, lastV_ = 0, ess_ = 0, rerun_ = 0;
    long long moves_ = 0, proposed_ = 0, accepted_ = 0;
    bool started_ = false;
};

} // namespace sma::est
