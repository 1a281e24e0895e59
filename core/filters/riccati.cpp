#include "filters/riccati.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <stdexcept>
#include <string>

namespace sma::kf {
namespace {

void requireShape(const Eigen::MatrixXd& M, Eigen::Index rows, Eigen::Index cols, const char* name)
{
    if (M.rows() != rows || M.cols() != cols)
        throw std::invalid_argument(std::string("solveDare: ") + name + " is "
                                    + std::to_string(M.rows()) + "x" + std::to_string(M.cols())
                                    + ", expected " + std::to_string(rows) + "x"
                                    + std::to_string(cols));
}

Eigen::MatrixXd sym(const Eigen::MatrixXd& M) { return 0.5 * (M + M.transpose()); }

} // namespace

Eigen::MatrixXd riccatiStep(const Eigen::MatrixXd& A, const Eigen::MatrixXd& H,
                            const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                            const Eigen::MatrixXd& P)
{
    const Eigen::MatrixXd S = H * P * H.transpose() + R;
    const Eigen::MatrixXd APHt = A * P * H.transpose();
    return sym(A * P * A.transpose() - APHt * S.ldlt().solve(APHt.transpose()) + Q);
}

Eigen::MatrixXd posteriorFromPrior(const Eigen::MatrixXd& Pprior, const Eigen::MatrixXd& H,
                                   const Eigen::MatrixXd& R)
{
    const Eigen::MatrixXd S = H * Pprior * H.transpose() + R;
    const Eigen::MatrixXd PHt = Pprior * H.transpose();
    return sym(Pprior - PHt * S.ldlt().solve(PHt.transpose()));
}

DareResult solveDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& H, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, int maxIterations, double tolerance)
{
    const Eigen::Index n = A.rows();
    const Eigen::Index m = H.rows();
    requireShape(A, n, n, "A");
    requireShape(H, m, n, "H");
    requireShape(Q, n, n, "Q");
    requireShape(R, m, m, "R");
    Eigen::LLT<Eigen::MatrixXd> rllt(R);
    if (rllt.info() != Eigen::Success)
        throw std::invalid_argument("solveDare: R is not positive definite");

    // The filtering DARE is the control DARE X = Ac^T X (I + G X)^-1 Ac + Q with
    // Ac = A^T and G = H^T R^-1 H (Woodbury on the gain term). SDA iterates
    //   W = I + G_k H_k
    //   A_{k+1} = A_k W^-1 A_k
    //   G_{k+1} = G_k + A_k W^-1 G_k A_k^T
    //   H_{k+1} = H_k + A_k^T H_k W^-1 A_k      -> H_k converges to X = P.
    Eigen::MatrixXd Ak = A.transpose();
    Eigen::MatrixXd Gk = sym(H.transpose() * rllt.solve(H));
    Eigen::MatrixXd Hk = sym(Q);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);

    DareResult result;
    for (int k = 0; k < maxIterations; ++k) {
        const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
        const Eigen::MatrixXd WinvA = W.solve(Ak);
        const Eigen::MatrixXd WinvG = W.solve(Gk);
        const Eigen::MatrixXd Hnext = sym(Hk + Ak.transpose() * Hk * WinvA);
        Gk = sym(Gk + Ak * WinvG * Ak.transpose());
        Ak = Ak * WinvA;
        const double change = (Hnext - Hk).norm();
        Hk = Hnext;
        result.iterations = k + 1;
        if (!Hk.allFinite()) break;
        if (change <= tolerance * Hk.norm()) {
            result.converged = true;
            break;
        }
    }
    result.P = Hk;
    const double scale = Hk.norm() > 0.0 ? Hk.norm() : 1.0;
    result.relativeResidual = (Hk - riccatiStep(A, H, Q, R, Hk)).norm() / scale;
    return result;
}

} // namespace sma::kf
