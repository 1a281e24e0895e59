// Covariance hygiene: ensurePositiveDefinite repairs or rejects, psdSquareRoot
// handles singular PSD matrices, and the Joseph-form update keeps P symmetric
// positive definite where the textbook P+ = (I - K H) P- does not.
#include "filters/kalman_covariance.h"
#include "filters/kalman_update.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace sma::kf {
namespace {

bool isPositiveDefinite(const Mat<2>& P) { return Eigen::LLT<Mat<2>>(P).info() == Eigen::Success; }

TEST(EnsurePositiveDefinite, LeavesAPositiveDefiniteMatrixAloneButSymmetrizesIt)
{
    Mat<3> P;
    P << 4.0, 1.0, 0.0,
         1.0 + 1e-9, 3.0, 0.5,
         0.0, 0.5, 2.0;
    EXPECT_EQ(ensurePositiveDefinite<3>(P), Health::Ok);
    EXPECT_EQ(P(0, 1), P(1, 0));
    EXPECT_DOUBLE_EQ(P(0, 1), 1.0 + 0.5e-9);
    EXPECT_EQ(P(2, 2), 2.0);
}

TEST(EnsurePositiveDefinite, RepairsAnIndefiniteMatrixAndReportsRecovered)
{
    Mat<2> P;
    P << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
    double minEig = 0.0;
    EXPECT_EQ(ensurePositiveDefinite<2>(P, 1e-12, &minEig), Health::Recovered);
    EXPECT_NEAR(minEig, -1.0, 1e-12);
    EXPECT_TRUE(isPositiveDefinite(P));
    const Vec<2> lambda = Eigen::SelfAdjointEigenSolver<Mat<2>>(P).eigenvalues();
    EXPECT_NEAR(lambda(1), 3.0, 1e-12);       // the positive direction is kept
    EXPECT_NEAR(lambda(0), 3e-12, 1e-15);     // the negative one clamped to the floor
}

TEST(EnsurePositiveDefinite, ReportsDivergedForNonFiniteEntries)
{
    Mat<2> P = Mat<2>::Identity();
    P(1, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(ensurePositiveDefinite<2>(P), Health::Diverged);
    P = Mat<2>::Identity();
    P(1, 1) = std::numeric_limits<double>::infinity();
    EXPECT_EQ(ensurePositiveDefinite<2>(P), Health::Diverged);
}

TEST(EnsurePositiveDefinite, ReportsDivergedWhenNoDirectionHasPositiveVariance)
{
    Mat<2> P = -Mat<2>::Identity();
    EXPECT_EQ(ensurePositiveDefinite<2>(P), Health::Diverged);
    P.setZero();
    EXPECT_EQ(ensurePositiveDefinite<2>(P), Health::Diverged);
}

TEST(EnsurePositiveDefinite, HandsOutTheCholeskyFactorOfTheCheckedMatrix)
{
    Mat<2> L = Mat<2>::Constant(7.0);
    Mat<2> P;
    P << 4.0, 1.0, 1.0 + 1e-9, 3.0;
    EXPECT_EQ(ensurePositiveDefinite<2>(P, 1e-12, nullptr, &L), Health::Ok);
    EXPECT_EQ(L(0, 1), 0.0);  // lower triangular
    EXPECT_LT((L * L.transpose() - P).norm(), 1e-12);

    P << 1.0, 2.0, 2.0, 1.0;  // indefinite: repaired first, then factored
    EXPECT_EQ(ensurePositiveDefinite<2>(P, 1e-12, nullptr, &L), Health::Recovered);
    EXPECT_TRUE(isPositiveDefinite(P));
    EXPECT_LT((L * L.transpose() - P).norm(), 1e-12);

    const Mat<2> before = L;
    P(0, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(ensurePositiveDefinite<2>(P, 1e-12, nullptr, &L), Health::Diverged);
    EXPECT_EQ(L, before);  // untouched
}

TEST(PsdSquareRoot, FactorsASingularSemiDefiniteMatrix)
{
    Mat<3> Q = Mat<3>::Zero();
    Q(1, 1) = 4.0;  // only one state has process noise
    Mat<3> S;
    ASSERT_TRUE(psdSquareRoot<3>(Q, S));
    EXPECT_LE((S * S.transpose() - Q).cwiseAbs().maxCoeff(), 1e-15);

    Mat<3> indefinite = Mat<3>::Identity();
    indefinite(2, 2) = -1.0;
    EXPECT_FALSE(psdSquareRoot<3>(indefinite, S));
}

// Constant-velocity model (dt = 10 ms) with a measurement far more precise than
// the prior (R = 1e-30 mm² against P = 1 mm²). The textbook update subtracts two
// numbers that agree to 30 digits: P(0,0) rounds to exactly 0 (or below), so P
// is never positive definite again. The Joseph form keeps the K R K^T term and
// stays positive definite at every one of 10^6 steps without a single repair.
TEST(JosephForm, KeepsCovariancePositiveDefiniteWhereTheNaiveUpdateFails)
{
    const double dt = 0.01, q = 1e-2, R = 1e-30;
    Mat<2> F;
    F << 1.0, dt, 0.0, 1.0;
    Mat<2> Q;
    Q << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
    const RowVec<2> H(1.0, 0.0);

    Mat<2> naive = Mat<2>::Identity();
    Gaussian<2> joseph;
    joseph.P = Mat<2>::Identity();
    FilterDiagnostics diag;
    long naiveNotPd = 0, josephNotPd = 0, josephAsymmetric = 0;
    constexpr long kSteps = 1000000;
    for (long k = 0; k < kSteps; ++k) {
        naive = F * naive * F.transpose() + Q;
        const Vec<2> K = naive * H.transpose() / ((H * naive * H.transpose()).value() + R);
        naive = ((Mat<2>::Identity() - K * H) * naive).eval();
        if (!isPositiveDefinite(naive)) ++naiveNotPd;

        predictLinearized<2>(joseph, F * joseph.x, F, Q, &diag);
        updateScalar<2>(joseph, 0.0, (H * joseph.x).value(), H, R, &diag);
        if (!isPositiveDefinite(joseph.P)) ++josephNotPd;
        if (joseph.P(0, 1) != joseph.P(1, 0)) ++josephAsymmetric;
    }
    EXPECT_GT(naiveNotPd, kSteps / 2) << "the naive form was expected to break here";
    EXPECT_EQ(josephNotPd, 0);
    EXPECT_EQ(josephAsymmetric, 0);
    EXPECT_EQ(diag.recoveries, 0);
    EXPECT_FALSE(diag.diverged);
    // The posterior position variance of a near-perfect measurement is ~R.
    EXPECT_GT(joseph.P(0, 0), 0.0);
    EXPECT_LT(joseph.P(0, 0), 10 * R);
}

// The naive form also loses symmetry (it is not a symmetric expression); here by
// a few percent of the off-diagonal term.
TEST(JosephForm, NaiveUpdateLosesSymmetryOnAnIllConditionedProblem)
{
    const double dt = 0.001, q = 1.0, R = 1e-24;
    Mat<2> F;
    F << 1.0, dt, 0.0, 1.0;
    Mat<2> Q;
    Q << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
    const RowVec<2> H(1.0, 0.0);
    Mat<2> naive = Mat<2>::Identity();
    double worstRelativeAsymmetry = 0.0;
    for (int k = 0; k < 20000; ++k) {
        naive = F * naive * F.transpose() + Q;
        const Vec<2> K = naive * H.transpose() / ((H * naive * H.transpose()).value() + R);
        naive = ((Mat<2>::Identity() - K * H) * naive).eval();
        worstRelativeAsymmetry = std::max(worstRelativeAsymmetry,
                                          std::abs(naive(0, 1) - naive(1, 0)) / std::abs(naive(0, 1)));
    }
    EXPECT_GT(worstRelativeAsymmetry, 1e-3);
}

} // namespace
} // namespace sma::kf
