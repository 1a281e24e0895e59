#include "estimators/thesis_ekf_implicit.h"

#include "filters/kalman_update.h"

namespace sma::est {

ThesisEkfImplicit::ThesisEkfImplicit(const SmaModel& model, const EstimatorSettings& settings)
    : ThesisFilterBase<2>(model, settings) {
    opt_.residualTolerance = kResidualTol;
    opt_.maxIterations = 50;
    reset();
}

Vec2 ThesisEkfImplicit::eta(const Vec2& x, const Vec2& guess, double dt, double V0, double V1, bool& ok,
                            bool explicitStep, WireState* segOut) {
    ok = true;
    const int n = thesisSubsteps(dt);
    const auto step = [&](const Vec2& y, const WireState& seg, double h, double, double vb) -> Vec2 {
        // The fallback (see predict): forward Euler on the same frozen segment.
        if (explicitStep) return y + h * filterModel_.rates(y(0), y(1), seg, vb);
        // 3.47-3.48: r(x) = x - y - h f(x, V(t_k)) = 0.
        const auto residual = [&](const Vec2& xn) -> Vec2 { return xn - y - h * filterModel_.rates(xn(0), xn(1), seg, vb); };
        // The guess: x_{k-1} (thesis) or, for the perturbed solves, the known root (scaled to
        // this sub-step when there are several).
        const Vec2 x0 = n == 1 ? guess : Vec2(y + (guess - x) / n);
        const numerics::SolveResult<2> r = numerics::solveDogleg<2>(residual, x0, opt_);
        ++solves_;
        evaluations_ += r.evaluations;
        if (!r.converged()) {
            ++unconverged_;
            if (!(r.residualNorm <= kAcceptResidual)) ok = false;
        }
        return r.x;
    };
    return filterModel_.propagate(x, dt, V0, V1, step, [](const Vec2&) { return ModelAdjust{}; }, segOut);
}

kf::Health ThesisEkfImplicit::predict(double dt, double V0, double V1) {
    // The solution map and its Jacobian (3.51 with the previous state perturbed, slip 9; the
    // perturbed roots start from xPred), all three by the same scheme.
    WireState segPrior;
    const Vec2 x = belief_.x;
    Vec2 xPred;
    kf::Mat<2> J;
    const auto solutionMap = [&](bool explicitStep) {
        bool ok = true, okT = true, okS = true;
        xPred = eta(x, x, dt, V0, V1, ok, explicitStep, &segPrior);
        Vec2 xp = x;
        xp(0) += kThesisStepT_C;
        J.col(0) = (eta(xp, Vec2(xPred + (xp - x)), dt, V0, V1, okT, explicitStep) - xPred) / kThesisStepT_C;
        xp = x;
        xp(1) += kThesisStepSigma_MPa;
        J.col(1) = (eta(xp, Vec2(xPred + (xp - x)), dt, V0, V1, okS, explicitStep) - xPred) / kThesisStepSigma_MPa;
        return ok && okT && okS;
    };
    const long long before = unconverged_;
    kf::Health h = kf::Health::Ok;
    if (!solutionMap(false)) {
        // The rates jump where a zone ends (the latent-heat term of the capacity and F5 drop
        // out when xi reaches its end value), so x - y - h f(x) can jump over zero: a step that
        // straddles the end of a fast transformation (the beam crosses a strip in a few
        // samples) then has no root at all. That is the scheme's limit, not divergence of the
        // filter: this step is taken by forward Euler on the same segment, and reported.
        if (!solutionMap(true) || !xPred.allFinite() || !J.allFinite()) {
            diag_.report(kf::Health::Diverged, "ekf-implicit", "implicit difference equations 3.47-3.48 have no root");
            return kf::Health::Diverged;
        }
        ++explicitSteps_;
        diag_.report(kf::Health::Recovered, "ekf-implicit",
                     "3.47-3.48 have no root across a zone boundary; explicit step taken");
        h = kf::Health::Recovered;
    } else if (unconverged_ != before) {
        diag_.report(kf::Health::Recovered, "ekf-implicit", "dogleg stopped early; small residual accepted");
        h = kf::Health::Recovered;
    }
    const kf::Mat<2> Q = settings_.q * kf::Mat<2>::Identity();
    h = kf::worse(h, kf::predictLinearized<2>(belief_, xPred, J, Q, &diag_));
    if (h == kf::Health::Diverged) return h;
    filterModel_.setSegment(segPrior);
    return h;
}

ThesisMeasurement ThesisEkfImplicit::correct(double z, double r) { return thesisEkfUpdate(belief_, filterModel_, z, r, &diag_); }

} // namespace sma::est
