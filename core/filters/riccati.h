#pragma once
// Steady state of a time-invariant Kalman filter: the discrete algebraic Riccati
// equation (DARE) for the a-priori covariance
//
//   P = A P A^T - A P H^T (H P H^T + R)^-1 H P A^T + Q
//
// solved by the structure-preserving doubling algorithm (SDA; Chu, Fan, Lin,
// Linear Algebra Appl. 396, 2005), which converges quadratically when (A, H) is
// detectable and (A, Q^1/2) stabilizable. Used to validate filters (their P-
// must converge to it) and to pick sensible initial covariances. Not a per-step
// routine: dynamic-size Eigen, allocates.
#include <Eigen/Core>

namespace sma::kf {

struct DareResult {
    Eigen::MatrixXd P;          // a-priori steady-state covariance
    int iterations = 0;
    bool converged = false;     // SDA increments fell below the tolerance
    double relativeResidual = 0.0;  // ||P - riccati(P)||_F / ||P||_F
};

// A: n×n transition, H: m×n measurement, Q: n×n process noise (PSD), R: m×m
// measurement noise (positive definite). Throws std::invalid_argument naming the
// argument whose dimensions do not fit or if R is not positive definite.
DareResult solveDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& H, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, int maxIterations = 100, double tolerance = 1e-15);

// One Riccati step applied to P (the right-hand side above).
Eigen::MatrixXd riccatiStep(const Eigen::MatrixXd& A, const Eigen::MatrixXd& H,
                            const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                            const Eigen::MatrixXd& P);

// The a-posteriori covariance P+ = P- - P- H^T (H P- H^T + R)^-1 H P- that goes
// with an a-priori P-.
Eigen::MatrixXd posteriorFromPrior(const Eigen::MatrixXd& Pprior, const Eigen::MatrixXd& H,
                                   const Eigen::MatrixXd& R);

} // namespace sma::kf
