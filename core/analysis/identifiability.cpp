// GCC 12 reports false "may be used uninitialized" warnings inside Eigen's fixed-size eigen solver;
// Eigen is included here first so that only its own lines are silenced.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop

#include "analysis/identifiability.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimators/selfsense_estimator.h"
#include "model/wire_deviation.h"
#include "sim/simulated_experiment.h"

namespace sma::analysis {

const std::array<const char*, kThetaSize>& thetaNames() {
    static const std::array<const char*, kThetaSize> n{"ln_h_scale",    "ln_cv_scale",   "dTtr_C",
                                                        "Rs_ohm",        "ln_Ks_scale",   "ln_rhoA_scale",
                                                        "ln_rhoM_scale", "sigma0_MPa"};
    return n;
}

MaterialParams applyTheta(const MaterialParams& p, SystemKind system, const ThetaVec& th) {
    ModelAdjust d;
    d.hScale = std::exp(th(kLnH));
    d.cvScale = std::exp(th(kLnCv));
    d.dTtr_C = th(kDTtr);
    d.Rseries_ohm = th(kRs);
    d.stiffScale = std::exp(th(kLnKs));
    MaterialParams q = deviated(p, system, d);
    q.material.rhoA *= std::exp(th(kLnRhoA));
    q.material.rhoM *= std::exp(th(kLnRhoM));
    // The pre-stress of the state the experiment starts from (as calibrate wire moves it).
    if (system == SystemKind::Beam && q.beam.initial) q.beam.initial->sigma0 += th(kSigma0);
    else q.initial.sigma0 += th(kSigma0);
    return q;
}

ThetaVec thetaBetween(const MaterialParams& nominal, const MaterialParams& plant, SystemKind system) {
    auto hAmbient = [&](const MaterialParams& p) {
        const SmaModel m(p, system);
        return m.heat().h(p.T_amb_C + 1.0, true);
    };
    const auto& a = nominal.material;
    const auto& b = plant.material;
    ThetaVec th;
    th(kLnH) = std::log(hAmbient(plant) / hAmbient(nominal));
    th(kLnCv) = std::log(b.Cva * plant.cvScale / (a.Cva * nominal.cvScale));
    th(kDTtr) = 0.25 * ((b.As - a.As) + (b.Af - a.Af) + (b.Ms - a.Ms) + (b.Mf - a.Mf));
    th(kRs) = plant.R_series_ohm - nominal.R_series_ohm;
    th(kLnKs) = system == SystemKind::Beam ? std::log(plant.beam.geometry.EI_Nmm2 / nominal.beam.geometry.EI_Nmm2)
                                           : std::log(plant.spring.Ks_N_per_mm / nominal.spring.Ks_N_per_mm);
    th(kLnRhoA) = std::log(b.rhoA / a.rhoA);
    th(kLnRhoM) = std::log(b.rhoM / a.rhoM);
    auto sigma0 = [&](const MaterialParams& p) {
        return system == SystemKind::Beam && p.beam.initial ? p.beam.initial->sigma0 : p.initial.sigma0;
    };
    th(kSigma0) = sigma0(plant) - sigma0(nominal);
    return th;
}

ThetaVec defaultDifferenceSteps() {
    ThetaVec s;
    s << 0.01, 0.01, 0.1, 0.01, 0.01, 0.005, 0.005, 0.5;
    return s;
}

namespace {

struct Record {
    std::vector<double> t, R, delta;
};

Record runNoiseless(const MaterialParams& p, SystemKind system, const Waveform& wave, const RecordSettings& rec) {
    SimulatedExperimentOptions o;
    o.dt_s = 1.0 / rec.rate_Hz;
    o.substep_s = std::min(rec.substep_s, o.dt_s);
    o.noiseR_ohm = 0.0;
    o.noiseLaser_mm = 0.0;
    o.noiseV_V = 0.0;
    Record r;
    runSimulatedExperiment(SmaModel(p, system), wave, o, [&](const ExperimentRow& row) {
        r.t.push_back(row.t_s);
        r.R.push_back(row.R_true_ohm);
        r.delta.push_back(row.delta_true_mm);
    });
    return r;
}

// g^T I^-1 g for a symmetric positive semi-definite information matrix I, robust to the very
// different scales of the components (Ω and MPa against ln-scales): Jacobi-scaled eigen decomposition.
// Directions without information are infinitely uncertain.
class InformationInverse {
public:
    explicit InformationInverse(const ThetaMat& I) {
        d_.setZero();
        for (int i = 0; i < n_; ++i) d_(i) = I(i, i) > 0 ? 1.0 / std::sqrt(I(i, i)) : 0.0;
        const ThetaMat M = d_.asDiagonal() * I * d_.asDiagonal();
        const Eigen::SelfAdjointEigenSolver<ThetaMat> es(M);
        lambda_ = es.eigenvalues();
        V_ = es.eigenvectors();
        const double lmax = lambda_.size() ? std::max(lambda_.maxCoeff(), 0.0) : 0.0;
        tol_ = 1e-14 * std::max(lmax, 1e-300);
    }
    // Quadratic form g^T I^-1 g (inf if g has a component the information does not reach).
    double quad(const ThetaVec& g) const {
        for (int i = 0; i < n_; ++i)
            if (d_(i) == 0.0 && g(i) != 0.0) return kNoPrior;
        const ThetaVec y = V_.transpose() * d_.cwiseProduct(g);
        double q = 0;
        const double scale = std::max(y.squaredNorm(), 1e-300);
        for (int i = 0; i < n_; ++i) {
            if (lambda_(i) <= tol_) {
                if (y(i) * y(i) > 1e-24 * scale) return kNoPrior;
                continue;
            }
            q += y(i) * y(i) / lambda_(i);
        }
        return q;
    }
    // I^-1 g; false if g reaches a direction without information.
    bool solve(const ThetaVec& g, ThetaVec& out) const {
        for (int i = 0; i < n_; ++i)
            if (d_(i) == 0.0 && g(i) != 0.0) return false;
        const ThetaVec y = V_.transpose() * d_.cwiseProduct(g);
        const double scale = std::max(y.squaredNorm(), 1e-300);
        ThetaVec z = ThetaVec::Zero();
        for (int i = 0; i < n_; ++i) {
            if (lambda_(i) <= tol_) {
                if (y(i) * y(i) > 1e-24 * scale) return false;
                continue;
            }
            z(i) = y(i) / lambda_(i);
        }
        out = d_.cwiseProduct(V_ * z);
        return true;
    }
    double variance(int j) const {
        ThetaVec e = ThetaVec::Zero();
        e(j) = 1.0;
        if (d_(j) == 0.0) return kNoPrior;
        return quad(e);
    }

private:
    static constexpr int n_ = kThetaSize;
    ThetaVec d_, lambda_;
    ThetaMat V_;
    double tol_ = 0;
};

} // namespace

Sensitivities computeSensitivities(const MaterialParams& plant, SystemKind system, const Waveform& wave,
                                   const RecordSettings& rec, const ThetaVec& step) {
    if (!(rec.rate_Hz > 0) || !std::isfinite(rec.rate_Hz))
        throw std::invalid_argument("identifiability: rate_Hz must be positive, got " + std::to_string(rec.rate_Hz));
    if (!(rec.substep_s > 0))
        throw std::invalid_argument("identifiability: substep_s must be positive, got " + std::to_string(rec.substep_s));
    for (int j = 0; j < kThetaSize; ++j)
        if (!(step(j) > 0))
            throw std::invalid_argument(std::string("identifiability: difference step of ") + thetaNames()[j] +
                                        " must be positive, got " + std::to_string(step(j)));
    Sensitivities s;
    const Record nominal = runNoiseless(plant, system, wave, rec);
    s.t_s = nominal.t;
    s.R_ohm = nominal.R;
    s.delta_mm = nominal.delta;
    const auto n = static_cast<Eigen::Index>(nominal.t.size());
    s.dR = Eigen::MatrixXd::Zero(n, kThetaSize);
    s.dDelta = Eigen::MatrixXd::Zero(n, kThetaSize);
    for (int j = 0; j < kThetaSize; ++j) {
        ThetaVec e = ThetaVec::Zero();
        e(j) = step(j);
        const Record up = runNoiseless(applyTheta(plant, system, e), system, wave, rec);
        const Record dn = runNoiseless(applyTheta(plant, system, -e), system, wave, rec);
        for (Eigen::Index k = 0; k < n; ++k) {
            const auto i = static_cast<std::size_t>(k);
            s.dR(k, j) = (up.R[i] - dn.R[i]) / (2.0 * step(j));
            s.dDelta(k, j) = (up.delta[i] - dn.delta[i]) / (2.0 * step(j));
        }
    }
    return s;
}

std::vector<PriorCase> selfsensePriorCases(const ParameterUncertainty& u) {
    const est::SelfsenseOptions opt(u);
    const est::ManifoldPriors& a = opt.learned;
    ThetaVec base = ThetaVec::Zero();  // the wire's constants: known
    base.head<kLearnedSize>() << a.lnAh_sd, a.lnAc_sd, a.dTtr_sd_C, a.Rs_sd_ohm, a.lnKs_sd;
    auto with = [&](double ks) {
        ThetaVec v = base;
        v(kLnKs) = ks;
        return v;
    };
    ThetaVec ksOnly = ThetaVec::Zero();
    // "B": the stiffness may be off by 3 % (twice the stated spread if more) with everything
    // else learned too: the case the design note's bounds table was made with.
    const double ksB = std::max(0.03, 2.0 * u.stiffness_rel_sd);
    ksOnly(kLnKs) = ksB;
    ThetaVec ksOnlyFlat = ThetaVec::Zero();
    ksOnlyFlat(kLnKs) = kNoPrior;
    ThetaVec flat = ThetaVec::Zero();
    flat.head<kLearnedSize>().setConstant(kNoPrior);
    return {
        {"A", "selfsense priors, hypothesis A (Ks as calibrated)", with(opt.learned.lnKs_sd)},
        {"B", "selfsense priors with the stiffness off by up to 3 %", with(ksB)},
        {"Ks-flat", "selfsense priors, no prior on Ks", with(kNoPrior)},
        {"Ks-known", "selfsense priors, Ks known exactly", with(0.0)},
        {"no-priors", "all five from the data alone", flat},
        {"Ks-only-B", "only ln Ks unknown, prior of hypothesis B", ksOnly},
        {"Ks-only-flat", "only ln Ks unknown, no prior", ksOnlyFlat},
    };
}

std::vector<PriorCase> wirePriorCases(const ParameterUncertainty& u, const WireSpread& w) {
    if (!(w.rho_rel_sd >= 0) || !(w.sigma0_sd_MPa >= 0))
        throw std::invalid_argument("identifiability: the wire's spreads must be >= 0");
    const ThetaVec a = selfsensePriorCases(u).front().sd;
    ThetaVec rho = a, s0 = a, both = a;
    rho(kLnRhoA) = rho(kLnRhoM) = both(kLnRhoA) = both(kLnRhoM) = w.rho_rel_sd;
    s0(kSigma0) = both(kSigma0) = w.sigma0_sd_MPa;
    return {
        {"A+wire", "hypothesis A, and the resistivities and sigma0 unknown", both},
        {"A+rho", "hypothesis A, and the resistivities unknown", rho},
        {"A+sigma0", "hypothesis A, and sigma0 unknown", s0},
    };
}

namespace {

void checkSizes(const Eigen::MatrixXd& dR, const Eigen::MatrixXd& dDelta, double noiseR_ohm) {
    if (dR.cols() != kThetaSize || dDelta.cols() != kThetaSize || dR.rows() != dDelta.rows())
        throw std::invalid_argument("identifiability: sensitivities must be n x " + std::to_string(kThetaSize) +
                                    " each, got " +
                                    std::to_string(dR.rows()) + " x " + std::to_string(dR.cols()) + " and " +
                                    std::to_string(dDelta.rows()) + " x " + std::to_string(dDelta.cols()));
    if (!(noiseR_ohm > 0) || !std::isfinite(noiseR_ohm))
        throw std::invalid_argument("identifiability: noise sd must be positive, got " + std::to_string(noiseR_ohm));
}

// Known components are not estimated: their rows and columns of the information become those
// of the identity and their displacement sensitivity zero, so they add nothing.
void parsePrior(const PriorCase& prior, ThetaVec& unknown, ThetaMat& P0inv) {
    unknown.setZero();
    P0inv.setZero();
    for (int j = 0; j < kThetaSize; ++j) {
        const double sd = prior.sd(j);
        if (std::isnan(sd) || sd < 0)
            throw std::invalid_argument("identifiability: prior '" + prior.name + "': sd of " + thetaNames()[j] +
                                        " must be >= 0 (0 known, inf no prior)");
        if (sd > 0) unknown(j) = 1.0;
        P0inv(j, j) = sd == 0 ? 1.0 : std::isfinite(sd) ? 1.0 / (sd * sd) : 0.0;
    }
}

} // namespace

Bound cramerRaoBound(const Eigen::MatrixXd& dR, const Eigen::MatrixXd& dDelta, double noiseR_ohm,
                     const PriorCase& prior) {
    checkSizes(dR, dDelta, noiseR_ohm);
    ThetaVec unknown;
    ThetaMat P0inv;
    parsePrior(prior, unknown, P0inv);
    const double r = noiseR_ohm * noiseR_ohm;
    const Eigen::Index n = dR.rows();
    Bound b;
    b.prior = prior.name;
    b.crbSd.setZero();
    b.causalSd_mm.assign(static_cast<std::size_t>(n), 0.0);
    if (unknown.sum() == 0 || n == 0) return b;

    const Eigen::MatrixXd S = dR * unknown.asDiagonal();
    const Eigen::MatrixXd G = dDelta * unknown.asDiagonal();
    const ThetaMat info = S.transpose() * S / r;
    const InformationInverse batch(ThetaMat(P0inv + info));
    for (int j = 0; j < kThetaSize; ++j)
        if (unknown(j) > 0) b.crbSd(j) = std::sqrt(batch.variance(j));
    double sumBatch = 0, sumCausal = 0;
    ThetaMat J = P0inv;
    for (Eigen::Index k = 0; k < n; ++k) {
        const ThetaVec s = S.row(k).transpose(), g = G.row(k).transpose();
        J.noalias() += s * s.transpose() / r;
        const double qb = batch.quad(g);
        const double qc = InformationInverse(J).quad(g);
        sumBatch += qb;
        sumCausal += qc;
        b.deltaBatchMax_mm = std::max(b.deltaBatchMax_mm, std::sqrt(qb));
        b.causalSd_mm[static_cast<std::size_t>(k)] = std::sqrt(qc);
    }
    b.deltaBatch_mm = std::sqrt(sumBatch / static_cast<double>(n));
    b.deltaCausal_mm = std::sqrt(sumCausal / static_cast<double>(n));
    return b;
}

LinearisedError linearisedError(const Eigen::MatrixXd& dR, const Eigen::MatrixXd& dDelta, double noiseR_ohm,
                                const PriorCase& prior, const ThetaVec& deviation) {
    checkSizes(dR, dDelta, noiseR_ohm);
    ThetaVec unknown;
    ThetaMat P0inv;
    parsePrior(prior, unknown, P0inv);
    const ThetaVec known = ThetaVec::Ones() - unknown;
    const ThetaVec devU = deviation.cwiseProduct(unknown), devK = deviation.cwiseProduct(known);
    const double r = noiseR_ohm * noiseR_ohm;
    const Eigen::Index n = dR.rows();
    LinearisedError e;
    if (n == 0) return e;
    const Eigen::MatrixXd Su = dR * unknown.asDiagonal(), Gu = dDelta * unknown.asDiagonal();
    const Eigen::VectorXd modelError = dR * devK;     // resistance signature of the known-but-wrong part
    const Eigen::VectorXd deltaError = dDelta * devK;  // displacement error it causes directly
    const ThetaVec priorPull = -(P0inv * devU).cwiseProduct(unknown);
    const ThetaMat infoAll = Su.transpose() * Su / r;
    const ThetaVec crossAll = Su.transpose() * modelError / r;

    // One sample's squared error and squared bias for an information state (Jinfo, cross).
    auto sampleError = [&](const ThetaMat& Jinfo, const ThetaVec& cross, Eigen::Index k, double& e2, double& b2) {
        const ThetaVec g = Gu.row(k).transpose();
        const InformationInverse inv(ThetaMat(P0inv + Jinfo));
        ThetaVec w;
        if (!inv.solve(g, w)) {
            e2 = b2 = kNoPrior;
            return;
        }
        const double bias = w.dot(cross + priorPull) - deltaError(k);
        b2 = bias * bias;
        e2 = b2 + w.dot(Jinfo * w);
    };
    double sb = 0, sbb = 0, sc = 0, scb = 0;
    ThetaMat J = ThetaMat::Zero();
    ThetaVec cross = ThetaVec::Zero();
    for (Eigen::Index k = 0; k < n; ++k) {
        const ThetaVec s = Su.row(k).transpose();
        J.noalias() += s * s.transpose() / r;
        cross += s * modelError(k) / r;
        double e2, b2;
        sampleError(infoAll, crossAll, k, e2, b2);
        sb += e2;
        sbb += b2;
        sampleError(J, cross, k, e2, b2);
        sc += e2;
        scb += b2;
    }
    const double dn = static_cast<double>(n);
    e.batch_mm = std::sqrt(sb / dn);
    e.batchBias_mm = std::sqrt(sbb / dn);
    e.causal_mm = std::sqrt(sc / dn);
    e.causalBias_mm = std::sqrt(scb / dn);
    return e;
}

ThetaVec dataOnlySd(const Eigen::MatrixXd& dR, double noiseR_ohm) {
    if (dR.cols() != kThetaSize)
        throw std::invalid_argument("identifiability: dR must have " + std::to_string(kThetaSize) + " columns");
    ThetaVec sd;
    for (int j = 0; j < kThetaSize; ++j) {
        const double info = dR.col(j).squaredNorm() / (noiseR_ohm * noiseR_ohm);
        sd(j) = info > 0 ? 1.0 / std::sqrt(info) : kNoPrior;
    }
    return sd;
}

} // namespace sma::analysis
