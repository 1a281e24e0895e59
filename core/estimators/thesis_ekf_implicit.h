#pragma once
// "ekf-implicit": the thesis's implicit-method EKF (3.6.1.1), the one it keeps for the rest
// of its work, on [T, sigma].
//  * Time update: the difference equations 3.47-3.48 with the unknowns (T, sigma at t_k) on
//    both sides, i.e. x_k = x_{k-1} + dt f(x_k, V_k) with the consistent rates f of
//    3.57-3.58 (slips 6-8) evaluated at the new point (Xa, Ya, Xb, Yb, psi1..4 at
//    (T_{t_k}, sigma_{t_k}); the voltage of the end of the interval, as backward Euler takes
//    everything there), solved every step by the trust-region dogleg (Powell hybrid) solver
//    from the initial guess x_{k-1} (3.6.1.1).
//  * J (3.51-3.52): forward differences of the solution map with respect to the previous
//    posterior *state*; the perturbed equations are solved again, from the unperturbed root
//    as the guess. (3.52 perturbs the guess instead, which gives J ~ 0 for a converged root:
//    docs/thesis-errata.md slip 9.)
//  * H (3.53-3.54): forward differences of Gamma (3.50) at the prior.
//  * P- = J P+ J^T + q I (3.7, 4.3.3); Joseph-form update (3.8-3.10).
// A solve that does not converge keeps the best point if its residual is small and reports
// a recovery. When the equations have no root (a step across the end of a fast
// transformation, where the rates jump), that step is taken by forward Euler and reported as
// a recovery; only a step that fails both ways is divergence. No heap allocation.
#include "estimators/thesis_filter_model.h"
#include "numerics/dogleg_solver.h"

namespace sma::est {

class ThesisEkfImplicit final : public ThesisFilterBase<2> {
public:
    ThesisEkfImplicit(const SmaModel& model, const EstimatorSettings& settings);
    std::string name() const override { return "ekf-implicit"; }

    // Residual tolerance of the implicit solve (°C and MPa, 2-norm) and the largest residual
    // accepted from a solve that stopped early.
    static constexpr double kResidualTol = 1e-10;
    static constexpr double kAcceptResidual = 1e-6;

    // Solver statistics since reset (for tests and the benchmark).
    long long solves() const { return solves_; }
    long long evaluations() const { return evaluations_; }
    long long unconverged() const { return unconverged_; }
    long long explicitSteps() const { return explicitSteps_; }  // steps with no implicit root

private:
    kf::Health predict(double dt, double V0, double V1) override;
    ThesisMeasurement correct(double z, double r) override;
    void resetExtra() override { solves_ = evaluations_ = unconverged_ = explicitSteps_ = 0; }
    // The process function eta (3.49): the root of 3.47-3.48; guess used for every sub-step.
    // explicitStep: forward Euler instead (the fallback of predict).
    Vec2 eta(const Vec2& x, const Vec2& guess, double dt, double V0, double V1, bool& ok, bool explicitStep,
             WireState* segOut = nullptr);

    numerics::DoglegOptions opt_;
    long long solves_ = 0, evaluations_ = 0, unconverged_ = 0, explicitSteps_ = 0;
};

} // namespace sma::est
