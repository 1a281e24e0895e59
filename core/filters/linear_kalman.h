#pragma once
// The textbook linear Kalman filter, kept deliberately independent of the generic
// machinery (kalman_update.h, kalman_unscented.h): it is the reference the EKF and
// UKF are tested against, so it uses the other common covariance form
// P+ = P- - K S K^T (thesis 5.16 / equivalent to 3.10 for the optimal gain)
// rather than the Joseph form.
//
//   x- = F x+ + u,   P- = F P+ F^T + Q
//   S = H P- H^T + R,   K = P- H^T S^-1,   x+ = x- + K (z - H x-),   P+ = P- - K S K^T
#include "filters/kalman_types.h"

#include <Eigen/Cholesky>

namespace sma::kf {

template <int N, int M = 1> class LinearKalman {
public:
    LinearKalman(const Vec<N>& x0, const Mat<N>& P0) : x_(x0), P_(P0) {}

    void predict(const Mat<N>& F, const Mat<N>& Q, const Vec<N>& u = Vec<N>::Zero())
    {
        x_ = F * x_ + u;
        P_ = F * P_ * F.transpose() + Q;
        P_ = (0.5 * (P_ + P_.transpose())).eval();
    }

    void update(const Vec<M>& z, const MatMN<M, N>& H, const Mat<M>& R)
    {
        S_ = H * P_ * H.transpose() + R;
        const MatMN<N, M> PHt = P_ * H.transpose();
        const MatMN<N, M> K = PHt * S_.inverse();
        innovation_ = z - H * x_;
        x_ += K * innovation_;
        P_ -= K * S_ * K.transpose();
        P_ = (0.5 * (P_ + P_.transpose())).eval();
        K_ = K;
    }

    const Vec<N>& x() const { return x_; }
    const Mat<N>& P() const { return P_; }
    const Vec<M>& innovation() const { return innovation_; }  // of the last update
    const Mat<M>& S() const { return S_; }                    // of the last update
    const MatMN<N, M>& K() const { return K_; }               // of the last update

private:
    Vec<N> x_;
    Mat<N> P_;
    Vec<M> innovation_ = Vec<M>::Zero();
    Mat<M> S_ = Mat<M>::Zero();
    MatMN<N, M> K_ = MatMN<N, M>::Zero();
};

} // namespace sma::kf
