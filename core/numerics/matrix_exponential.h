#pragma once
// Transition matrices of a linearized model x' = A x over a sample interval dt.
//
//  expmSecondOrder(A, dt) = I + A dt + (A dt)^2 / 2        thesis 6.30 (accurate
//                           while ||A dt|| << 1, true at 1 kHz for the SMA model)
//  expm(M)                exact matrix exponential (Eigen's unsupported
//                           MatrixFunctions: scaling and squaring with Padé)
//  discretizeVanLoan(A, Qc, dt)  F = e^{A dt} and the exactly discretized process
//                           noise Qd = ∫0^dt e^{A s} Qc e^{A^T s} ds (Van Loan 1978),
//                           for the time-varying-Q filters.
#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>

namespace sma::numerics {

template <int N>
Eigen::Matrix<double, N, N> expmSecondOrder(const Eigen::Matrix<double, N, N>& A, double dt)
{
    const Eigen::Matrix<double, N, N> Adt = A * dt;
    return Eigen::Matrix<double, N, N>::Identity() + Adt + 0.5 * (Adt * Adt);
}

template <int N> Eigen::Matrix<double, N, N> expm(const Eigen::Matrix<double, N, N>& M)
{
    return M.exp();
}

template <int N> struct Discretized {
    Eigen::Matrix<double, N, N> F;
    Eigen::Matrix<double, N, N> Qd;
};

template <int N>
Discretized<N> discretizeVanLoan(const Eigen::Matrix<double, N, N>& A,
                                 const Eigen::Matrix<double, N, N>& Qc, double dt)
{
    // exp([[-A, Qc], [0, A^T]] dt) = [[., F^-1 Qd], [0, F^T]].
    Eigen::Matrix<double, 2 * N, 2 * N> M = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
    M.template topLeftCorner<N, N>() = -A * dt;
    M.template topRightCorner<N, N>() = Qc * dt;
    M.template bottomRightCorner<N, N>() = A.transpose() * dt;
    const Eigen::Matrix<double, 2 * N, 2 * N> E = M.exp();
    Discretized<N> d;
    d.F = E.template bottomRightCorner<N, N>().transpose();
    d.Qd = d.F * E.template topRightCorner<N, N>();
    d.Qd = (0.5 * (d.Qd + d.Qd.transpose())).eval();
    return d;
}

} // namespace sma::numerics
