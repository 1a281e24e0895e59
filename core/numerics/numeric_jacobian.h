#pragma once
// Finite-difference Jacobians of fixed-size functions (no heap).
//
// Step per component j: h_j = relative * max(|x_j|, absoluteFloor_j), rounded so
// that x_j + h_j - x_j == h_j exactly. The relative step defaults to sqrt(eps)
// (forward) and cbrt(eps) (central), the error-optimal choices for a function
// computed to full precision. Pass `typical` magnitudes when components have very
// different units (e.g. °C vs MPa) and may sit near zero.
//
// f may return an Eigen vector of any fixed size M or a plain double (then the
// result is the 1×N gradient row, e.g. the measurement Jacobian H of 3.53).
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace sma::numerics {

inline constexpr double kForwardStep = 1.4901161193847656e-08;  // sqrt(DBL_EPSILON)
inline constexpr double kCentralStep = 6.0554544523933395e-06;  // cbrt(DBL_EPSILON)

namespace detail {
template <class R> struct OutputRows {
    static constexpr int value = std::decay_t<R>::RowsAtCompileTime;
};
template <> struct OutputRows<double> {
    static constexpr int value = 1;
};
template <class F, int N>
using Output = std::decay_t<std::invoke_result_t<F&, const Eigen::Matrix<double, N, 1>&>>;

template <class F, int N>
constexpr int outputRows = std::is_arithmetic_v<Output<F, N>> ? 1 : OutputRows<Output<F, N>>::value;

template <int M, class R> Eigen::Matrix<double, M, 1> asVector(const R& r)
{
    if constexpr (std::is_arithmetic_v<R>) {
        Eigen::Matrix<double, 1, 1> v;
        v(0) = r;
        return v;
    } else {
        return r;
    }
}

inline double stepFor(double xj, double relative, double floor)
{
    const double h = relative * std::max(std::abs(xj), floor);
    volatile double xp = xj + h;  // make the step exactly representable
    return xp - xj;
}
} // namespace detail

template <class F, int N>
using JacobianOf = Eigen::Matrix<double, detail::outputRows<F, N>, N>;

// Forward difference, reusing a known f(x) (N extra evaluations).
template <int N, class F>
JacobianOf<F, N> jacobianForward(F&& f, const Eigen::Matrix<double, N, 1>& x,
                                 const Eigen::Matrix<double, detail::outputRows<F, N>, 1>& fx,
                                 double relative = kForwardStep,
                                 const Eigen::Matrix<double, N, 1>& typical = Eigen::Matrix<double, N, 1>::Ones())
{
    constexpr int M = detail::outputRows<F, N>;
    JacobianOf<F, N> J;
    Eigen::Matrix<double, N, 1> xp = x;
    for (int j = 0; j < N; ++j) {
        const double h = detail::stepFor(x(j), relative, typical(j));
        xp(j) = x(j) + h;
        J.col(j) = (detail::asVector<M>(f(static_cast<const Eigen::Matrix<double, N, 1>&>(xp))) - fx) / h;
        xp(j) = x(j);
    }
    return J;
}

// Forward difference (N + 1 evaluations).
template <int N, class F>
JacobianOf<F, N> jacobianForward(F&& f, const Eigen::Matrix<double, N, 1>& x,
                                 double relative = kForwardStep,
                                 const Eigen::Matrix<double, N, 1>& typical = Eigen::Matrix<double, N, 1>::Ones())
{
    constexpr int M = detail::outputRows<F, N>;
    const Eigen::Matrix<double, M, 1> fx = detail::asVector<M>(f(x));
    return jacobianForward<N>(f, x, fx, relative, typical);
}

// Central difference (2N evaluations, error O(h^2)).
template <int N, class F>
JacobianOf<F, N> jacobianCentral(F&& f, const Eigen::Matrix<double, N, 1>& x,
                                 double relative = kCentralStep,
                                 const Eigen::Matrix<double, N, 1>& typical = Eigen::Matrix<double, N, 1>::Ones())
{
    constexpr int M = detail::outputRows<F, N>;
    JacobianOf<F, N> J;
    Eigen::Matrix<double, N, 1> xp = x;
    for (int j = 0; j < N; ++j) {
        const double h = detail::stepFor(x(j), relative, typical(j));
        xp(j) = x(j) + h;
        const Eigen::Matrix<double, M, 1> fp =
            detail::asVector<M>(f(static_cast<const Eigen::Matrix<double, N, 1>&>(xp)));
        xp(j) = x(j) - h;
        const Eigen::Matrix<double, M, 1> fm =
            detail::asVector<M>(f(static_cast<const Eigen::Matrix<double, N, 1>&>(xp)));
        xp(j) = x(j);
        J.col(j) = (fp - fm) / (2.0 * h);
    }
    return J;
}

} // namespace sma::numerics
