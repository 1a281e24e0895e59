#pragma once
// Fixed-size nonlinear equation solver f(x) = 0, x in R^N: Powell's hybrid
// (trust-region dogleg) method in the form of MINPACK's hybrd/hybrj (Moré,
// Garbow, Hillstrom 1980), with the Jacobian recomputed after every accepted
// step instead of Broyden updates (N is 2..8 here, so a fresh forward-difference
// Jacobian costs only N evaluations and keeps the method robust near the kinks
// of the piecewise SMA phase kinetics).
//
// Per iteration: Newton step p_N = -J^-1 f; Cauchy step p_C along the scaled
// steepest descent -D^-2 J^T f; the dogleg step is p_N if it fits in the trust
// region ||D p|| <= delta, else the point where the path p_C -> p_N leaves it.
// The step is accepted when ||f|| actually drops (ratio of actual to predicted
// reduction >= 1e-4); delta shrinks on poor agreement and grows on good. D holds
// the running maximum of the Jacobian column norms (MINPACK mode 1), so badly
// scaled problems (Powell's) are handled.
//
// Status:
//   Converged      ||f||_2 <= residualTolerance, or a full Newton step was
//                  accepted whose length is <= stepTolerance (relative).
//   MaxIterations  the iteration limit was reached first.
//   Stalled        the trust region collapsed or ||f|| stopped decreasing without
//                  reaching a root (a local minimum of ||f||, or no root at all).
//   NonFinite      f or J was non-finite at the starting point / an accepted point.
// The returned x is always the best (lowest ||f||) point found, and finite.
//
// No heap allocation: everything is fixed-size; residual and Jacobian are
// template callables, residual(const Vec&) -> Vec, jacobian(const Vec&) -> Mat.
#include "numerics/numeric_jacobian.h"

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace sma::numerics {

enum class SolveStatus : std::uint8_t { Converged, MaxIterations, Stalled, NonFinite };

const char* solveStatusName(SolveStatus s);

struct DoglegOptions {
    int maxIterations = 100;          // trial steps (each costs one residual evaluation)
    double residualTolerance = 1e-10; // on ||f||_2, in the residual's units
    double stepTolerance = 1e-13;     // relative: ||D p|| <= tol * (||D x|| + tol)
    double initialRadiusFactor = 100.0; // delta0 = factor * ||D x0|| (or factor if x0 = 0)
    double jacobianStep = kForwardStep; // forward-difference relative step
    int maxSlowIterations = 20;       // consecutive accepted steps improving ||f||^2 by < 0.1 % -> Stalled
};

template <int N> struct SolveResult {
    Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();
    Eigen::Matrix<double, N, 1> f = Eigen::Matrix<double, N, 1>::Zero();  // residual at x
    double residualNorm = std::numeric_limits<double>::infinity();
    int iterations = 0;
    int evaluations = 0;   // residual evaluations, including finite differences
    int jacobians = 0;
    SolveStatus status = SolveStatus::MaxIterations;
    bool converged() const { return status == SolveStatus::Converged; }
};

namespace detail {

// Newton step p = -J^-1 f; false if J is numerically singular. Small N use the
// closed-form inverse (much cheaper than a pivoted LU for the 2x2 implicit SMA
// step), singular when |det J| <= 1e-14 * prod ||J_col|| (Hadamard's bound).
template <int N>
bool newtonStep(const Eigen::Matrix<double, N, N>& J, const Eigen::Matrix<double, N, 1>& f,
                Eigen::Matrix<double, N, 1>& p)
{
    if constexpr (N <= 4) {
        const double det = J.determinant();
        const double hadamard = J.colwise().norm().prod();
        if (!(std::abs(det) > 1e-14 * hadamard)) return false;
        p = -(J.inverse() * f);
    } else {
        const Eigen::FullPivLU<Eigen::Matrix<double, N, N>> lu(J);
        if (!lu.isInvertible()) return false;
        p = lu.solve(-f);
    }
    return p.allFinite();
}

// What one Jacobian gives the trust-region steps until the next: J, the variable scaling D
// (the largest column norms seen so far), the Newton step (when J is regular), the scaled
// gradient of 0.5 ||f||^2 and the Cauchy point along -D^-2 J^T f.
template <int N>
struct DoglegModel {
    using V = Eigen::Matrix<double, N, 1>;
    Eigen::Matrix<double, N, N> J;
    V D = V::Zero();
    V pNewton = V::Zero(), gradS = V::Zero(), pCauchy = V::Zero();
    bool haveNewton = false;

    // J is taken as given (finite); f is the residual where it was evaluated.
    void relinearize(const V& f) {
        for (int j = 0; j < N; ++j) {
            const double cn = J.col(j).norm();
            D(j) = std::max(D(j), cn > 0.0 ? cn : (D(j) > 0.0 ? D(j) : 1.0));
        }
        haveNewton = newtonStep<N>(J, f, pNewton);
        gradS = (J.transpose() * f).cwiseQuotient(D);
        const V dir = -gradS.cwiseQuotient(D);
        const double jd = (J * dir).squaredNorm();
        pCauchy = jd > 0.0 ? V(dir * (gradS.squaredNorm() / jd)) : V::Zero();
    }

    // The dogleg step inside ||D p|| <= delta: the Newton step when it fits, else the
    // (shortened) Cauchy step, else the point where the path between them leaves the region.
    V step(double delta, bool& isNewton) const {
        isNewton = false;
        if (haveNewton && D.cwiseProduct(pNewton).norm() <= delta) {
            isNewton = true;
            return pNewton;
        }
        const double cauchyLen = D.cwiseProduct(pCauchy).norm();
        if (cauchyLen >= delta || !haveNewton) return cauchyLen > delta ? V(pCauchy * (delta / cauchyLen)) : pCauchy;
        const V a = D.cwiseProduct(pCauchy);
        const V b = D.cwiseProduct(pNewton - pCauchy);
        const double bb = b.squaredNorm(), ab = a.dot(b);
        const double c = a.squaredNorm() - delta * delta;  // < 0
        const double tau = (-ab + std::sqrt(ab * ab - bb * c)) / bb;
        return pCauchy + tau * (pNewton - pCauchy);
    }
};

// Trust-radius update from the ratio of actual to predicted reduction (hybrd's constants).
inline void updateTrustRadius(double ratio, double pnorm, double& delta, int& successes)
{
    if (ratio < 0.1) {
        successes = 0;
        delta = 0.5 * std::min(delta, pnorm);
    } else {
        ++successes;
        if (ratio >= 0.5 || successes > 1) delta = std::max(delta, 2.0 * pnorm);
        if (std::abs(ratio - 1.0) <= 0.1) delta = 2.0 * pnorm;
    }
}

// The residual at x + p and the step's actual and predicted reduction of ||f||^2 (relative),
// with their ratio; a non-finite residual counts as a failed step.
template <int N>
struct TrialStep {
    Eigen::Matrix<double, N, 1> x, f;
    double fNorm = 0, actual = 0, ratio = 0;
};

template <int N, class F>
TrialStep<N> tryStep(F& residual, SolveResult<N>& r, const Eigen::Matrix<double, N, N>& J,
                     const Eigen::Matrix<double, N, 1>& p)
{
    using V = Eigen::Matrix<double, N, 1>;
    TrialStep<N> t;
    t.x = r.x + p;
    t.f = residual(static_cast<const V&>(t.x));
    ++r.evaluations;
    const bool finiteTrial = t.f.allFinite();
    t.fNorm = finiteTrial ? t.f.norm() : std::numeric_limits<double>::infinity();
    t.actual = finiteTrial ? 1.0 - (t.fNorm / r.residualNorm) * (t.fNorm / r.residualNorm) : -1.0;
    const double linNorm = (r.f + J * p).norm();
    const double predicted = 1.0 - (linNorm / r.residualNorm) * (linNorm / r.residualNorm);
    t.ratio = predicted > 0.0 ? t.actual / predicted : (t.actual > 0.0 ? 1.0 : 0.0);
    return t;
}

// jac(x, fx, result) returns J at x and adds its residual evaluations to result.
template <int N, class F, class Jac>
SolveResult<N> doglegCore(F& residual, Jac&& jac, const Eigen::Matrix<double, N, 1>& x0,
                          const DoglegOptions& opt)
{
    using V = Eigen::Matrix<double, N, 1>;
    SolveResult<N> r;
    r.x = x0;
    r.f = residual(static_cast<const V&>(r.x));
    r.evaluations = 1;
    if (!x0.allFinite() || !r.f.allFinite()) {
        r.status = SolveStatus::NonFinite;
        return r;
    }
    r.residualNorm = r.f.norm();
    if (r.residualNorm <= opt.residualTolerance) {
        r.status = SolveStatus::Converged;
        return r;
    }

    DoglegModel<N> model;
    double delta = 0.0;
    bool needJacobian = true;
    bool firstStep = true;
    int slow = 0;
    int successes = 0;

    for (int it = 0; it < opt.maxIterations; ++it) {
        r.iterations = it + 1;
        if (needJacobian) {
            model.J = jac(static_cast<const V&>(r.x), static_cast<const V&>(r.f), r);
            ++r.jacobians;
            if (!model.J.allFinite()) {
                r.status = SolveStatus::NonFinite;
                return r;
            }
            model.relinearize(r.f);
            if (firstStep) {
                delta = opt.initialRadiusFactor * model.D.cwiseProduct(r.x).norm();
                if (!(delta > 0.0)) delta = opt.initialRadiusFactor;
            }
            needJacobian = false;
        }
        if (!model.haveNewton && !(model.gradS.squaredNorm() > 0.0)) {  // stationary, singular J
            r.status = SolveStatus::Stalled;
            return r;
        }

        bool isNewton = false;
        const V p = model.step(delta, isNewton);
        const double pnorm = model.D.cwiseProduct(p).norm();
        if (firstStep) delta = std::min(delta, pnorm);
        firstStep = false;

        const TrialStep<N> trial = tryStep<N>(residual, r, model.J, p);
        updateTrustRadius(trial.ratio, pnorm, delta, successes);

        if (trial.ratio >= 1e-4) {
            slow = trial.actual < 1e-3 ? slow + 1 : 0;
            r.x = trial.x;
            r.f = trial.f;
            r.residualNorm = trial.fNorm;
            needJacobian = true;
            if (r.residualNorm <= opt.residualTolerance) {
                r.status = SolveStatus::Converged;
                return r;
            }
            const double xnorm = model.D.cwiseProduct(r.x).norm();
            if (isNewton && pnorm <= opt.stepTolerance * (xnorm + opt.stepTolerance)) {
                r.status = SolveStatus::Converged;
                return r;
            }
        }
        if (slow >= opt.maxSlowIterations) {
            r.status = SolveStatus::Stalled;
            return r;
        }
        const double xnorm = model.D.cwiseProduct(r.x).norm();
        if (delta <= opt.stepTolerance * (xnorm + opt.stepTolerance)) {
            r.status = SolveStatus::Stalled;
            return r;
        }
    }
    r.status = SolveStatus::MaxIterations;
    return r;
}

} // namespace detail

// Solve with forward-difference Jacobian (N extra evaluations per accepted step).
template <int N, class F>
SolveResult<N> solveDogleg(F&& residual, const Eigen::Matrix<double, N, 1>& x0,
                           const DoglegOptions& opt = {})
{
    auto jac = [&](const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, 1>& fx,
                   SolveResult<N>& r) {
        r.evaluations += N;
        return Eigen::Matrix<double, N, N>(jacobianForward<N>(residual, x, fx, opt.jacobianStep));
    };
    return detail::doglegCore<N>(residual, jac, x0, opt);
}

// Solve with a user Jacobian: jacobian(const Vec&) -> Mat (N×N).
template <int N, class F, class J>
SolveResult<N> solveDogleg(F&& residual, J&& jacobian, const Eigen::Matrix<double, N, 1>& x0,
                           const DoglegOptions& opt = {})
{
    auto jac = [&](const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, 1>&,
                   SolveResult<N>&) { return Eigen::Matrix<double, N, N>(jacobian(x)); };
    return detail::doglegCore<N>(residual, jac, x0, opt);
}

} // namespace sma::numerics
