#include "estimators/parameter_bank.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace sma::est {

namespace {
constexpr int N = ManifoldUkf::N;
constexpr int NP = N - 1;  // the parameters: [lnAh, lnAc, dTtr, Rs, lnKs] (x without T)
using VecP = Eigen::Matrix<double, NP, 1>;
using MatP = Eigen::Matrix<double, NP, NP>;

VecP priorMean(const ManifoldPriors& p) {
    VecP m;
    m << p.lnAh_mean, 0.0, 0.0, 0.0, p.lnKs_mean;
    return m;
}
VecP priorSd(const ManifoldPriors& p) {
    VecP s;
    s << p.lnAh_sd, p.lnAc_sd, p.dTtr_sd_C, p.Rs_sd_ohm, std::max(p.lnKs_sd, 1e-6);
    return s;
}

// log of the terms' prior Gaussian sum over (lnAh, lnAc, dTtr) (equal shares) at x3.
double logPriorAt(const std::vector<const ManifoldUkf*>& terms, const Eigen::Vector3d& x3) {
    std::vector<double> l;
    for (const ManifoldUkf* f : terms) {
        const Eigen::Vector3d sd = priorSd(f->priors()).head<3>();
        const Eigen::Vector3d z = (x3 - priorMean(f->priors()).head<3>()).cwiseQuotient(sd);
        l.push_back(-0.5 * z.squaredNorm() - sd.array().log().sum());
    }
    const double m = *std::max_element(l.begin(), l.end());
    double s = 0;
    for (double x : l) s += std::exp(x - m);
    return m + std::log(s / double(l.size()));
}

// The mixture's moments over the parameters: the first pass's posterior.
void mixtureMoments(const std::vector<const ManifoldUkf*>& terms, const std::vector<double>& w, VecP& mu, MatP& P) {
    double wsum = 0;
    for (double x : w) wsum += x;
    mu = VecP::Zero();
    for (std::size_t i = 0; i < terms.size(); ++i) mu += w[i] / wsum * terms[i]->belief().x.tail<NP>();
    P = MatP::Zero();
    for (std::size_t i = 0; i < terms.size(); ++i) {
        const VecP d = terms[i]->belief().x.tail<NP>() - mu;
        P += w[i] / wsum * (terms[i]->belief().P.bottomRightCorner<NP, NP>() + d * d.transpose());
    }
}

// The ridge's scaled covariance: (lnAh, lnAc, dTtr) in the prior's units (the terms share A's
// spreads but for h's split: the first term's will do).
Eigen::Matrix3d scaledHeatCovariance(const std::vector<const ManifoldUkf*>& terms, const MatP& P) {
    const Eigen::Vector3d s3 = priorSd(terms.front()->priors()).head<3>();
    return s3.asDiagonal().inverse() * P.topLeftCorner<3, 3>() * s3.asDiagonal().inverse();
}
} // namespace

double ridgeLength(const std::vector<const ManifoldUkf*>& terms, const std::vector<double>& w) {
    VecP mu;
    MatP P;
    mixtureMoments(terms, w, mu, P);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scaledHeatCovariance(terms, P));
    return std::sqrt(std::max(0.0, eig.eigenvalues()(2)));
}

std::vector<BankMember> ridgeBank(const std::vector<const ManifoldUkf*>& terms, const std::vector<double>& w,
                                  int members, double spacing) {
    VecP mu;
    MatP P;
    mixtureMoments(terms, w, mu, P);
    // The ridge: the major axis of (lnAh, lnAc, dTtr) in the prior's units.
    const Eigen::Vector3d s3 = priorSd(terms.front()->priors()).head<3>();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scaledHeatCovariance(terms, P));
    VecP a = VecP::Zero();  // u = a^T theta
    a.head<3>() = eig.eigenvectors().col(2).cwiseQuotient(s3);
    const VecP Pa = P * a;
    const double varU = std::max(a.dot(Pa), 1e-300);
    // Given u, the rest of the heat balance as the first pass left it (its correlations with u
    // move the mean along the ridge); 1e-4 of u's variance kept (positive definite).
    const Eigen::Vector3d Pa3 = Pa.head<3>();
    const Eigen::Matrix3d Pc = P.topLeftCorner<3, 3>() - (1.0 - 1e-4) * Pa3 * Pa3.transpose() / varU;
    // R_s and the stiffness start from their prior: learned again from the first pass's posterior
    // they count the data twice and walk off (s_K 0.995 for the first pass's 0.998 on a
    // constant-chain Cv x 0.9 thesis-partial record, seed 24: 0.0071 mm against 0.0031). A start
    // from the prior for the heat balance too (given u) fails where A needs its Gaussian sum
    // over h (h x 1.3 thesis-partial on the rig, seed 21: 0.15 mm): docs/decisions.md, entry 65.
    const ManifoldPriors& pr = terms.back()->priors();
    std::vector<BankMember> bank;
    const int half = members / 2;
    for (int i = -half; i <= half; ++i) {
        BankMember m;
        m.start.x.setZero();
        m.start.P.setZero();
        const Eigen::Vector3d x3 = mu.head<3>() + Pa3 / std::sqrt(varU) * (spacing * double(i));
        m.start.x.segment<3>(1) = x3;
        m.start.x(4) = 0.0;
        m.start.x(5) = pr.lnKs_mean;
        m.start.P.block<3, 3>(1, 1) = 0.5 * (Pc + Pc.transpose());
        m.start.P(4, 4) = pr.Rs_sd_ohm * pr.Rs_sd_ohm;
        m.start.P(5, 5) = std::max(pr.lnKs_sd, 1e-6) * std::max(pr.lnKs_sd, 1e-6);
        m.logPrior = logPriorAt(terms, x3);
        bank.push_back(m);
    }
    return bank;
}

double innovationLogLikelihood(const Estimate& e, double S) {
    if (!(S > 0) || e.health == kf::Health::Skipped || !std::isfinite(e.innov_ohm)) return 0.0;
    return -0.5 * (std::log(2.0 * std::numbers::pi * S) + e.innov_ohm * e.innov_ohm / S);
}

} // namespace sma::est
