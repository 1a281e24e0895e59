#pragma once
// Unscented Kalman filter steps (thesis 5.2.1, additive noise).
//
//  unscentedPredict        5.4-5.8: spread points from the posterior, push each
//                          through f, weighted mean and covariance + Q.
//  unscentedUpdateScalar   5.10-5.16 for one scalar measurement, either
//     (a) on points regenerated from the a-priori belief (x-, P-), or
//     (b) on a given point set: the thesis's own choice (5.10 applies Gamma to the
//         transformed points of 5.6). Pass the propagated points as they are
//         (literal thesis: P_Y and P_XY then miss Q), or augmentWithProcessNoise()
//         of them (consistent with Q; equals the KF on a linear model).
//
// f and h are any callables (lambdas; templates, so no std::function and no heap):
//   f(const Vec<N>&) -> Vec<N>,   h(const Vec<N>&) -> double.
// Steps are transactional like the EKF ones: on Diverged the belief is unchanged.
#include "filters/kalman_covariance.h"
#include "filters/kalman_types.h"
#include "filters/kalman_update.h"
#include "filters/sigma_points.h"

#include <cmath>

namespace sma::kf {

// Time update. If `propagated` is given it receives the transformed points
// (for reuse in the measurement update).
template <int N, class F>
Health unscentedPredict(Gaussian<N>& g, F&& f, const NoDeduce<Mat<N>>& Q, const SigmaScheme& scheme,
                        SigmaPoints<N>* propagated = nullptr, FilterDiagnostics* diag = nullptr)
{
    SigmaPoints<N> pts;
    Health health = generateSigmaPoints<N>(g, scheme, pts, diag);
    if (health == Health::Diverged) return health;
    for (int i = 0; i < SigmaPoints<N>::count; ++i) {
        const Vec<N> xi = pts.X.col(i);
        pts.X.col(i) = f(xi);  // 5.6
    }
    if (!pts.X.allFinite() || !Q.allFinite()) {
        reportTo(diag, Health::Diverged, "unscentedPredict",
                 "model returned a non-finite sigma point (or Q non-finite); step undone");
        return Health::Diverged;
    }
    const Gaussian<N> backup = g;
    g.x = sigmaMean<N, 2 * N + 1>(pts.X, pts.wm);                    // 5.7
    g.P = sigmaCovariance<N, 2 * N + 1>(pts.X, pts.wc, g.x) + Q;     // 5.8
    health = worse(health, detail::finishCovariance<N>(g, backup, "unscentedPredict", diag));
    if (propagated != nullptr && health != Health::Diverged) *propagated = pts;
    return health;
}

// Measurement update on a given point set (mode (b) above). The points must
// describe the current a-priori belief g (their weighted mean is g.x).
template <int N, int P, class H>
ScalarUpdate<N> unscentedUpdateScalar(Gaussian<N>& g, const SigmaPoints<N, P>& pts, double z, H&& h,
                                      double R, FilterDiagnostics* diag = nullptr)
{
    ScalarUpdate<N> out;
    Vec<P> y;
    for (int i = 0; i < P; ++i) {
        const Vec<N> xi = pts.X.col(i);
        y(i) = h(xi);  // 5.10
    }
    // 5.11, shifted by y0 for the same reason as sigmaMean.
    double yMean = 0.0;
    for (int i = 1; i < P; ++i) yMean += pts.wm(i) * (y(i) - y(0));
    yMean += y(0);
    out.zPred = yMean;
    if (!std::isfinite(z)) {
        out.health = Health::Skipped;
        reportTo(diag, out.health, "unscentedUpdateScalar", "non-finite measurement skipped", z);
        return out;
    }
    const Vec<P> dy = y.array() - yMean;
    const double Py = (pts.wc.array() * dy.array().square()).sum() + R;          // 5.12
    const Vec<N> Pxy = (pts.X.colwise() - g.x) * (pts.wc.asDiagonal() * dy);      // 5.13
    out.innovation = z - yMean;
    out.S = Py;
    if (!y.allFinite() || !std::isfinite(R) || !(Py > 0.0) || !std::isfinite(Py) || !Pxy.allFinite()) {
        out.health = Health::Diverged;
        reportTo(diag, out.health, "unscentedUpdateScalar",
                 "non-finite predicted measurement/R or P_Y <= 0; update not applied", Py);
        return out;
    }
    out.nis = out.innovation * out.innovation / Py;
    out.K = Pxy / Py;                                                               // 5.15
    const Gaussian<N> backup = g;
    g.x += out.K * out.innovation;                                                  // 5.14
    g.P -= Py * (out.K * out.K.transpose());                                        // 5.16
    out.health = detail::finishCovariance<N>(g, backup, "unscentedUpdateScalar", diag);
    return out;
}

// Measurement update on points regenerated from the a-priori belief (mode (a)).
template <int N, class H>
ScalarUpdate<N> unscentedUpdateScalar(Gaussian<N>& g, double z, H&& h, double R,
                                      const SigmaScheme& scheme, FilterDiagnostics* diag = nullptr)
{
    SigmaPoints<N> pts;
    const Health gen = generateSigmaPoints<N>(g, scheme, pts, diag);
    if (gen == Health::Diverged) {
        ScalarUpdate<N> out;
        out.health = gen;
        return out;
    }
    ScalarUpdate<N> out = unscentedUpdateScalar<N, 2 * N + 1>(g, pts, z, h, R, diag);
    if (out.health != Health::Skipped && out.health != Health::Diverged)
        out.health = worse(out.health, gen);
    return out;
}

} // namespace sma::kf
