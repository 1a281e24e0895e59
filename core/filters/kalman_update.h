#pragma once
// The linearized (EKF) building blocks every SMA estimator shares:
//  * predictLinearized: x <- xPred, P <- F P F^T + Q          (thesis 3.6, 3.7)
//  * updateScalar:      one scalar measurement, Joseph form     (thesis 3.8-3.10)
//  * update:            the same for an M-dimensional measurement.
//
// Why Joseph form: the textbook P+ = (I - K H) P- (3.10) is only correct for the
// optimal K and loses symmetry/positive definiteness to round-off when R is small
// compared with H P H^T (the resistance measurement is very precise). The Joseph
// form P+ = (I-KH) P- (I-KH)^T + K R K^T is a sum of two PSD terms, so it stays
// PSD for any K. See tests/core/kalman_joseph_form_test.cpp for the difference.
//
// Every step is transactional: if it produces non-finite numbers or a P that
// cannot be repaired, the belief is restored to its value before the step and
// Health::Diverged is returned (and reported). Nothing here allocates.
#include "filters/kalman_covariance.h"
#include "filters/kalman_types.h"

#include <cmath>

namespace sma::kf {

// Result of a scalar measurement update. innovation = z - zPred (thesis 3.8),
// S = H P- H^T + R (the innovation variance, the inverse in 3.9),
// nis = innovation^2 / S (normalized innovation squared, chi^2 with 1 dof for a
// consistent filter), K the gain (3.9).
template <int N> struct ScalarUpdate {
    double innovation = 0.0;
    double zPred = 0.0;
    double S = 0.0;
    double nis = 0.0;
    Vec<N> K = Vec<N>::Zero();
    Health health = Health::Ok;
};

template <int N, int M> struct Update {
    Vec<M> innovation = Vec<M>::Zero();
    Mat<M> S = Mat<M>::Zero();
    double nis = 0.0;
    MatMN<N, M> K = MatMN<N, M>::Zero();
    Health health = Health::Ok;
};

namespace detail {
// Common tail of every step: symmetrize + positive-definiteness check + report;
// restores `backup` on divergence.
template <int N>
Health finishCovariance(Gaussian<N>& g, const Gaussian<N>& backup, const char* stage,
                        FilterDiagnostics* diag)
{
    if (!g.x.allFinite()) {
        g = backup;
        reportTo(diag, Health::Diverged, stage, "state became non-finite; step undone");
        return Health::Diverged;
    }
    double minEig = 0.0;
    const Health h = ensurePositiveDefinite<N>(g.P, 1e-12, &minEig);
    if (h == Health::Recovered) {
        reportTo(diag, h, stage, "P not positive definite; eigenvalues clamped", minEig);
    } else if (h == Health::Diverged) {
        g = backup;
        reportTo(diag, h, stage, "P non-finite or not repairable; step undone", minEig);
    }
    return h;
}
} // namespace detail

// Time update of a linearized model: the caller computes the predicted mean
// xPred = eta(x+, u) with its own integrator (implicit solve or Dormand-Prince)
// and the Jacobian F = d eta / dx at the previous posterior (docs/thesis-errata.md slip 9:
// perturb the previous state, not the root finder's guess).
template <int N>
Health predictLinearized(Gaussian<N>& g, const NoDeduce<Vec<N>>& xPred,
                         const NoDeduce<Mat<N>>& F, const NoDeduce<Mat<N>>& Q,
                         FilterDiagnostics* diag = nullptr)
{
    const Gaussian<N> backup = g;
    if (!xPred.allFinite() || !F.allFinite() || !Q.allFinite()) {
        reportTo(diag, Health::Diverged, "predictLinearized",
                 "model returned a non-finite state, Jacobian or Q; step undone");
        return Health::Diverged;
    }
    g.x = xPred;
    g.P = F * backup.P * F.transpose() + Q;
    return detail::finishCovariance<N>(g, backup, "predictLinearized", diag);
}

// Scalar measurement update (the hot path: one resistance sample per step).
// zPred = Gamma(x-) and H = d Gamma / dx at x-, R the measurement variance
// (thesis M_n, Ω²). A non-finite z is skipped (Health::Skipped, belief unchanged):
// a glitch in the data must not kill the filter. A non-finite zPred/H/R or S <= 0
// is divergence of the model/filter.
template <int N>
ScalarUpdate<N> updateScalar(Gaussian<N>& g, double z, double zPred, const NoDeduce<RowVec<N>>& H,
                             double R, FilterDiagnostics* diag = nullptr)
{
    ScalarUpdate<N> out;
    out.zPred = zPred;
    if (!std::isfinite(z)) {
        out.health = Health::Skipped;
        reportTo(diag, out.health, "updateScalar", "non-finite measurement skipped", z);
        return out;
    }
    const Vec<N> PHt = g.P * H.transpose();
    out.innovation = z - zPred;
    out.S = (H * PHt).value() + R;
    if (!std::isfinite(zPred) || !H.allFinite() || !std::isfinite(R) || !(out.S > 0.0)
        || !std::isfinite(out.S)) {
        out.health = Health::Diverged;
        reportTo(diag, out.health, "updateScalar",
                 "non-finite prediction/H/R or innovation variance S <= 0; update not applied",
                 out.S);
        return out;
    }
    out.nis = out.innovation * out.innovation / out.S;
    out.K = PHt / out.S;

    const Gaussian<N> backup = g;
    g.x += out.K * out.innovation;
    // Joseph form: P+ = A P- A^T + K R K^T with A = I - K H.
    const Mat<N> A = Mat<N>::Identity() - out.K * H;
    g.P = A * backup.P * A.transpose() + R * (out.K * out.K.transpose());
    out.health = detail::finishCovariance<N>(g, backup, "updateScalar", diag);
    return out;
}

// M-dimensional measurement update (Joseph form), for vector measurements and tests.
template <int N, int M>
Update<N, M> update(Gaussian<N>& g, const NoDeduce<Vec<M>>& z, const NoDeduce<Vec<M>>& zPred,
                    const NoDeduce<MatMN<M, N>>& H, const NoDeduce<Mat<M>>& R,
                    FilterDiagnostics* diag = nullptr)
{
    Update<N, M> out;
    if (!z.allFinite()) {
        out.health = Health::Skipped;
        reportTo(diag, out.health, "update", "non-finite measurement skipped");
        return out;
    }
    const MatMN<N, M> PHt = g.P * H.transpose();
    out.innovation = z - zPred;
    out.S = H * PHt + R;
    symmetrize<M>(out.S);
    Eigen::LLT<Mat<M>> llt(out.S);
    if (!zPred.allFinite() || !H.allFinite() || !R.allFinite() || !out.S.allFinite()
        || llt.info() != Eigen::Success) {
        out.health = Health::Diverged;
        reportTo(diag, out.health, "update",
                 "non-finite prediction/H/R or innovation covariance S not positive definite; "
                 "update not applied");
        return out;
    }
    // K = P H^T S^-1, computed as (S^-1 H P)^T since S and P are symmetric.
    out.K = llt.solve(PHt.transpose()).transpose();
    out.nis = out.innovation.dot(llt.solve(out.innovation));

    const Gaussian<N> backup = g;
    g.x += out.K * out.innovation;
    const Mat<N> A = Mat<N>::Identity() - out.K * H;
    g.P = A * backup.P * A.transpose() + out.K * R * out.K.transpose();
    out.health = detail::finishCovariance<N>(g, backup, "update", diag);
    return out;
}

} // namespace sma::kf
