#pragma once
// "pf": a bootstrap particle filter over the unknowns selfsense learns - the heat-transfer and
// heat-capacity scales, the common transformation-temperature shift, the series resistance and
// the bias stiffness (theta = [ln a_h, ln a_c, dTtr, R_s, ln s_K], priors from the set's
// "uncertainty") - with each particle a whole wire (the plant model of chapter 3 under its
// theta, started from the set's known initial state). Every sample moves each particle through
// the heat balance and weighs it by N(R_meas; R(particle), r); when the effective sample size
// falls below half, the particles are resampled (systematic) and theta is rejuvenated by the
// Liu-West kernel (shrink to the mean by a, jitter with (1 - a^2) x the weighted covariance), so
// a static theta does not collapse to a few values. The estimate is the weighted mean of the
// particles' displacements; the band their weighted spread plus a model-error floor.
// Deterministic (a fixed seed, re-seeded by reset()); no allocation per step.
#include <cstdint>
#include <random>
#include <vector>

#include "estimators/estimator.h"

namespace sma::est {

struct ParticleFilterOptions {
    int particles = 256;
    double substep_s = 5e-3;   // RK4 sub-step of the particles' heat balance
    double shrink = 0.98;      // Liu-West a (discount 0.99-ish)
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
        double R = 0, delta = 0;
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
