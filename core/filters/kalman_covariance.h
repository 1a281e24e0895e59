#pragma once
// Covariance hygiene shared by all filters: symmetrize, test positive
// definiteness, repair an indefinite P, and take a square root for sigma points.
//
// Why: round-off in P = F P F^T + Q and in the measurement update slowly breaks
// symmetry and, with tiny R or near-unobservable states, can push an eigenvalue
// below zero. An indefinite P gives S <= 0 or a NaN Cholesky factor a few steps
// later. We repair it (and count the repair) instead of letting NaNs appear.
#include "filters/kalman_types.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace sma::kf {

// P <- (P + P^T) / 2.
template <int N> inline void symmetrize(Mat<N>& P)
{
    // Element-wise so no aliasing temporary is needed.
    for (int i = 0; i < N; ++i)
        for (int j = i + 1; j < N; ++j) {
            const double m = 0.5 * (P(i, j) + P(j, i));
            P(i, j) = m;
            P(j, i) = m;
        }
}

// Symmetrizes P, then:
//  * any non-finite entry                  -> Diverged (P untouched otherwise);
//  * Cholesky (LLT) succeeds               -> Ok;
//  * otherwise eigen-decomposes P and clamps every eigenvalue to at least
//    relFloor * (sum of the positive eigenvalues), rebuilds P = V diag(l) V^T
//    and returns Recovered (Diverged if no eigenvalue is positive or the
//    rebuilt P still fails Cholesky).
// minEigenvalue, if given, receives the smallest eigenvalue before the repair
// (NaN when no repair was needed). factor, if given, receives the Cholesky factor L
// (L L^T = P) of the final P unless Diverged: a filter that spreads its next sigma points
// from this same P need not factor it a second time.
template <int N>
Health ensurePositiveDefinite(Mat<N>& P, double relFloor = 1e-12, double* minEigenvalue = nullptr,
                              Mat<N>* factor = nullptr)
{
    if (minEigenvalue != nullptr) *minEigenvalue = std::numeric_limits<double>::quiet_NaN();
    if (!P.allFinite()) return Health::Diverged;
    symmetrize<N>(P);
    Eigen::LLT<Mat<N>> llt(P);
    if (llt.info() == Eigen::Success) {
        if (factor != nullptr) *factor = llt.matrixL();
        return Health::Ok;
    }

    Eigen::SelfAdjointEigenSolver<Mat<N>> eig(P);
    if (eig.info() != Eigen::Success) return Health::Diverged;
    Vec<N> lambda = eig.eigenvalues();
    if (minEigenvalue != nullptr) *minEigenvalue = lambda.minCoeff();
    const double positiveSum = lambda.cwiseMax(0.0).sum();
    if (!(positiveSum > 0.0) || !std::isfinite(positiveSum)) return Health::Diverged;
    const double floor = relFloor * positiveSum;
    lambda = lambda.cwiseMax(floor);
    P = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
    symmetrize<N>(P);
    Eigen::LLT<Mat<N>> again(P);
    if (again.info() != Eigen::Success) return Health::Diverged;
    if (factor != nullptr) *factor = again.matrixL();
    return Health::Recovered;
}

// Lower factor S with S S^T = A for a symmetric positive semi-definite A.
// Tries Cholesky; falls back to pivoted LDL^T (A = T^T L D L^T T) with tiny
// negative pivots (round-off, |d| <= 1e-12 max|d|) set to zero, which covers the
// singular-but-valid case (e.g. a process noise Q with zero rows). Returns false
// if A is indefinite or non-finite; S is then unspecified.
template <int N> bool psdSquareRoot(const Mat<N>& A, Mat<N>& S)
{
    if (!A.allFinite()) return false;
    Eigen::LLT<Mat<N>> llt(A);
    if (llt.info() == Eigen::Success) {
        S = llt.matrixL();
        return true;
    }
    Eigen::LDLT<Mat<N>> ldlt(A);
    if (ldlt.info() != Eigen::Success) return false;
    Vec<N> d = ldlt.vectorD();
    const double scale = d.cwiseAbs().maxCoeff();
    if (d.minCoeff() < -1e-12 * scale) return false;
    d = d.cwiseMax(0.0).cwiseSqrt();
    const Mat<N> L = ldlt.matrixL();
    S = ldlt.transpositionsP().transpose() * (L * d.asDiagonal());
    return true;
}

} // namespace sma::kf
