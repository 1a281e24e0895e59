#pragma once
// Sigma points of the unscented transform (thesis 5.4-5.5 and the scaled
// unscented transform of Julier 2002 / van der Merwe 2004).
//
// One parametrization covers both schemes. With c = alpha^2 (n + kappa) (= n + lambda):
//   X0 = x,  X_i = x + col_i(sqrt(c P)),  X_{n+i} = x - col_i(sqrt(c P)),  i = 1..n
//   Wm0 = (c - n) / c,  Wc0 = Wm0 + 1 - alpha^2 + beta,  W_i = 1 / (2c)
// The thesis scheme is alpha = 1, beta = 0: Wm0 = Wc0 = kappa/(n+kappa) and
// W_i = 1/(2(n+kappa)) - the corrected 5.5 (docs/thesis-errata.md slip 10; the printed
// 1/(n+kappa) makes the weights sum to 5/3). The points are spread from the
// previous *posterior* P+ (slip 11: 5.4 prints P-).
#include "filters/kalman_covariance.h"
#include "filters/kalman_types.h"

#include <cmath>

namespace sma::kf {

struct SigmaScheme {
    double alpha = 1.0;
    double beta = 0.0;
    double kappa = 0.0;

    // Thesis 5.4-5.5 (slip 10 fixed). kappa = 3 - n is Julier's classic choice.
    static constexpr SigmaScheme thesis(double kappa) { return SigmaScheme{1.0, 0.0, kappa}; }
    // Scaled unscented transform; beta = 2 is optimal for a Gaussian prior.
    static constexpr SigmaScheme scaled(double alpha, double beta = 2.0, double kappa = 0.0)
    {
        return SigmaScheme{alpha, beta, kappa};
    }
    // c = n + lambda must be positive for the points to exist.
    constexpr double spread(int n) const { return alpha * alpha * (n + kappa); }
    constexpr bool valid(int n) const { return spread(n) > 0.0 && alpha > 0.0; }
};

// The 2n+1 weights (all points i >= 1 share W_i).
struct SigmaWeights {
    double spread = 0.0;  // c: points sit at x ± sqrt(c P) columns
    double wm0 = 0.0;
    double wc0 = 0.0;
    double wi = 0.0;
};

inline SigmaWeights sigmaWeights(const SigmaScheme& s, int n)
{
    SigmaWeights w;
    w.spread = s.spread(n);
    w.wm0 = (w.spread - n) / w.spread;
    w.wc0 = w.wm0 + 1.0 - s.alpha * s.alpha + s.beta;
    w.wi = 1.0 / (2.0 * w.spread);
    return w;
}

// A weighted point set: columns of X with mean weights wm and covariance weights wc.
// P is the number of points (2N+1 normally, 4N+1 after augmentWithProcessNoise).
template <int N, int P = 2 * N + 1> struct SigmaPoints {
    static constexpr int count = P;
    MatMN<N, P> X = MatMN<N, P>::Zero();
    Vec<P> wm = Vec<P>::Zero();
    Vec<P> wc = Vec<P>::Zero();
};

// Weighted mean, written as X0 + sum_i wm_i (X_i - X0): identical to sum wm_i X_i
// when the weights sum to 1, but free of the cancellation the large opposite-sign
// weights of a small-alpha scheme would cause.
template <int N, int P> Vec<N> sigmaMean(const MatMN<N, P>& X, const Vec<P>& wm)
{
    Vec<N> m = Vec<N>::Zero();
    for (int i = 1; i < P; ++i) m += wm(i) * (X.col(i) - X.col(0));
    return X.col(0) + m;
}

// sum_i wc_i (X_i - m)(X_i - m)^T.
template <int N, int P> Mat<N> sigmaCovariance(const MatMN<N, P>& X, const Vec<P>& wc, const Vec<N>& m)
{
    const MatMN<N, P> D = X.colwise() - m;
    // Coefficient-based product: at these sizes (N <= 8) it beats Eigen's blocked kernel.
    const MatMN<N, P> DW = D * wc.asDiagonal();
    return DW.lazyProduct(D.transpose());
}

// The 2N+1 points x, x ± sqrt(c) col_i(S) for a square root S S^T = P (thesis 5.4).
template <int N>
void spreadSigmaPoints(const Vec<N>& x, const Mat<N>& S, const SigmaWeights& w, SigmaPoints<N>& out)
{
    const double c = std::sqrt(w.spread);
    out.X.col(0) = x;
    for (int i = 0; i < N; ++i) {
        out.X.col(1 + i) = x + c * S.col(i);
        out.X.col(1 + N + i) = x - c * S.col(i);
    }
    out.wm.setConstant(w.wi);
    out.wc.setConstant(w.wi);
    out.wm(0) = w.wm0;
    out.wc(0) = w.wc0;
}

// Fills `out` with the 2N+1 points of `g` (thesis 5.4). If P has no square root
// (indefinite), the points are spread from a repaired copy (Recovered). Returns
// Diverged for an invalid scheme or a non-finite / irreparable P.
template <int N>
Health generateSigmaPoints(const Gaussian<N>& g, const SigmaScheme& scheme, SigmaPoints<N>& out,
                           FilterDiagnostics* diag = nullptr)
{
    if (!scheme.valid(N)) {
        reportTo(diag, Health::Diverged, "generateSigmaPoints",
                 "sigma scheme has alpha <= 0 or n + lambda <= 0", scheme.spread(N));
        return Health::Diverged;
    }
    if (!g.x.allFinite()) {
        reportTo(diag, Health::Diverged, "generateSigmaPoints", "non-finite mean");
        return Health::Diverged;
    }
    const SigmaWeights w = sigmaWeights(scheme, N);
    Health health = Health::Ok;
    Mat<N> S;
    if (!psdSquareRoot<N>(g.P, S)) {
        Mat<N> repaired = g.P;
        double minEig = 0.0;
        health = ensurePositiveDefinite<N>(repaired, 1e-12, &minEig);
        if (health == Health::Ok) health = Health::Recovered;  // LLT passes after symmetrizing
        if (health == Health::Diverged || !psdSquareRoot<N>(repaired, S)) {
            reportTo(diag, Health::Diverged, "generateSigmaPoints",
                     "P has no square root and could not be repaired", minEig);
            return Health::Diverged;
        }
        reportTo(diag, health, "generateSigmaPoints",
                 "P not positive semi-definite; points spread from a repaired P", minEig);
    }
    spreadSigmaPoints<N>(g.x, S, w, out);
    return health;
}

// Reuse of the time-update points in the measurement update, made consistent
// with the process noise: the propagated 2N+1 points carry F P F^T but not Q, so
// 2N points Y0 ± sqrt(c Q) columns are appended around the propagated centre Y0
// (van der Merwe 2004, "augmented" additive-noise UKF). Their weights W_i are
// taken from the centre weights, so the mean is unchanged and the covariance
// gains exactly Q; for linear f and h this reproduces the Kalman filter.
// Returns Diverged if Q is not positive semi-definite.
template <int N>
Health augmentWithProcessNoise(const SigmaPoints<N>& propagated, const NoDeduce<Mat<N>>& Q,
                               SigmaPoints<N, 4 * N + 1>& out, FilterDiagnostics* diag = nullptr)
{
    Mat<N> S;
    if (!psdSquareRoot<N>(Q, S)) {
        reportTo(diag, Health::Diverged, "augmentWithProcessNoise",
                 "process noise Q is not positive semi-definite");
        return Health::Diverged;
    }
    const double wi = propagated.wc(1);
    const double spread = 1.0 / (2.0 * wi);
    S *= std::sqrt(spread);
    out.X.template leftCols<2 * N + 1>() = propagated.X;
    out.wm.template head<2 * N + 1>() = propagated.wm;
    out.wc.template head<2 * N + 1>() = propagated.wc;
    for (int i = 0; i < N; ++i) {
        out.X.col(2 * N + 1 + i) = propagated.X.col(0) + S.col(i);
        out.X.col(3 * N + 1 + i) = propagated.X.col(0) - S.col(i);
    }
    out.wm.template tail<2 * N>().setConstant(wi);
    out.wc.template tail<2 * N>().setConstant(wi);
    out.wm(0) -= 2 * N * wi;
    out.wc(0) -= 2 * N * wi;
    return Health::Ok;
}

} // namespace sma::kf
