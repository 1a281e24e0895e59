#pragma once
// Explicit one-step integrators for y' = f(t, y), y in R^N (fixed size, no heap).
//
//  dopriStep   Dormand & Prince (1980) RK5(4) pair, the thesis's "RKDP" (3.6.1.2):
//              6 stages give the 5th-order solution (local extrapolation); a 7th
//              (FSAL) stage is evaluated only when the embedded error estimate
//              y5 - y4 is requested.
//  rk4Step     classic 4th-order Runge-Kutta.
//  dopriIntegrate  adaptive DP5(4) from t0 to t1 with error control, for time
//              updates whose sample interval is too long for one step.
//
// f(double t, const Vec<N>& y) -> Vec<N>.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace sma::numerics {

// Butcher tableau of Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19-26.
namespace dopri {
inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                        a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                        a64 = 49.0 / 176, a65 = -5103.0 / 18656;
// 5th-order weights (= row 7 of A: first same as last).
inline constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                        b5 = -2187.0 / 6784, b6 = 11.0 / 84;
// b5th - b4th (the embedded 4th-order weights are 5179/57600, 0, 7571/16695,
// 393/640, -92097/339200, 187/2100, 1/40).
inline constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                        e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
} // namespace dopri

template <int N, class F>
Eigen::Matrix<double, N, 1> dopriStep(F&& f, double t, const Eigen::Matrix<double, N, 1>& y, double h,
                                      Eigen::Matrix<double, N, 1>* errEstimate = nullptr)
{
    using V = Eigen::Matrix<double, N, 1>;
    using namespace dopri;
    const V k1 = f(t, y);
    const V k2 = f(t + c2 * h, V(y + h * (a21 * k1)));
    const V k3 = f(t + c3 * h, V(y + h * (a31 * k1 + a32 * k2)));
    const V k4 = f(t + c4 * h, V(y + h * (a41 * k1 + a42 * k2 + a43 * k3)));
    const V k5 = f(t + c5 * h, V(y + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
    const V k6 = f(t + h, V(y + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
    const V y5 = y + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    if (errEstimate != nullptr) {
        const V k7 = f(t + h, y5);
        *errEstimate = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    }
    return y5;
}

template <int N, class F>
Eigen::Matrix<double, N, 1> rk4Step(F&& f, double t, const Eigen::Matrix<double, N, 1>& y, double h)
{
    using V = Eigen::Matrix<double, N, 1>;
    const V k1 = f(t, y);
    const V k2 = f(t + 0.5 * h, V(y + 0.5 * h * k1));
    const V k3 = f(t + 0.5 * h, V(y + 0.5 * h * k2));
    const V k4 = f(t + h, V(y + h * k3));
    return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

struct DopriOptions {
    double relTol = 1e-8;
    double absTol = 1e-10;
    double initialStep = 0.0;  // 0: the whole interval first
    double minStep = 0.0;      // 0: |t1 - t0| * 1e-12
    int maxSteps = 10000;      // accepted + rejected
};

template <int N> struct IntegrateResult {
    Eigen::Matrix<double, N, 1> y = Eigen::Matrix<double, N, 1>::Zero();
    double t = 0.0;            // where integration stopped (t1 on success)
    int accepted = 0;
    int rejected = 0;
    int evaluations = 0;
    bool ok = false;           // reached t1 with finite y
    double lastStep = 0.0;     // a good first step for the next call
};

// Adaptive Dormand-Prince from t0 to t1 (either direction), error per component
// |err_i| <= absTol + relTol * max(|y_i|, |y_new_i|) (Hairer-Norsett-Wanner II.4).
template <int N, class F>
IntegrateResult<N> dopriIntegrate(F&& f, double t0, const Eigen::Matrix<double, N, 1>& y0, double t1,
                                  const DopriOptions& opt = {})
{
    using V = Eigen::Matrix<double, N, 1>;
    IntegrateResult<N> r;
    r.y = y0;
    r.t = t0;
    const double span = t1 - t0;
    if (span == 0.0) {
        r.ok = y0.allFinite();
        return r;
    }
    const double dir = span > 0.0 ? 1.0 : -1.0;
    const double minStep = opt.minStep > 0.0 ? opt.minStep : std::abs(span) * 1e-12;
    double h = opt.initialStep > 0.0 ? std::min(opt.initialStep, std::abs(span)) : std::abs(span);
    while ((t1 - r.t) * dir > 0.0) {
        if (r.accepted + r.rejected >= opt.maxSteps) return r;
        const bool last = h >= std::abs(t1 - r.t);
        const double hs = last ? t1 - r.t : dir * h;
        V err;
        const V yNew = dopriStep<N>(f, r.t, r.y, hs, &err);
        r.evaluations += 7;
        double errNorm = 0.0;
        bool finite = yNew.allFinite() && err.allFinite();
        if (finite) {
            for (int i = 0; i < N; ++i) {
                const double sc = opt.absTol + opt.relTol * std::max(std::abs(r.y(i)), std::abs(yNew(i)));
                errNorm = std::max(errNorm, std::abs(err(i)) / sc);
            }
        }
        if (finite && errNorm <= 1.0) {
            r.t = last ? t1 : r.t + hs;
            r.y = yNew;
            ++r.accepted;
            r.lastStep = std::abs(hs);
            const double grow = errNorm > 0.0 ? 0.9 * std::pow(errNorm, -0.2) : 5.0;
            h = std::abs(hs) * std::clamp(grow, 0.2, 5.0);
        } else {
            ++r.rejected;
            const double shrink = finite ? std::max(0.2, 0.9 * std::pow(errNorm, -0.2)) : 0.25;
            h = std::abs(hs) * shrink;
            if (h < minStep) return r;
        }
    }
    r.ok = r.y.allFinite();
    return r;
}

} // namespace sma::numerics
