#include "estimators/thesis_ekf_varq.h"

#include <Eigen/Cholesky>

#include "filters/kalman_update.h"
#include "numerics/matrix_exponential.h"
#include "numerics/runge_kutta.h"

namespace sma::est {

namespace {
constexpr double kEpsH = 1e-4;   // relative step of the h scale
constexpr double kEpsT = 1e-3;   // °C step of the transformation temperatures

void scaleConvection(MaterialParams& p, double f) {
    p.convection.scale *= f;
    if (p.beam.convection) p.beam.convection->scale *= f;
}
} // namespace

ThesisEkfVarq::ThesisEkfVarq(const SmaModel& model, const EstimatorSettings& settings, const VarqPrior& prior)
    : ThesisFilterBase<2>(model, settings), prior_(prior) {
    perturbed_.reserve(NP);
    for (int j = 0; j < NP; ++j) {
        MaterialParams p = model.params();
        SmaMaterial& m = p.material;
        switch (j) {
        case 0: scaleConvection(p, 1.0 + kEpsH); eps_[j] = kEpsH; break;       // h
        case 1: m.Ms += kEpsT; m.Mf += kEpsT; eps_[j] = kEpsT; break;          // Ms (WM fixed)
        case 2: m.As += kEpsT; m.Af += kEpsT; eps_[j] = kEpsT; break;          // As (WA fixed)
        case 3: m.Af += kEpsT; eps_[j] = kEpsT; break;                         // WA = Af - As
        case 4: m.Mf -= kEpsT; eps_[j] = kEpsT; break;                         // WM = Ms - Mf
        }
        perturbed_.emplace_back(p, model.bias().clone());
    }
    kf::Vec<NP> sd;
    sd << prior_.hScale_sd, prior_.temp_sd_C, prior_.temp_sd_C, prior_.temp_sd_C, prior_.temp_sd_C;
    info0_ = sd.cwiseProduct(sd).cwiseInverse().asDiagonal();
    reset();
}

void ThesisEkfVarq::resetExtra() {
    S_.setZero();
    info_ = info0_;
    Cp_ = info_.inverse();
    Q_ = settings_.q * kf::Mat<2>::Identity();
}

kf::Health ThesisEkfVarq::predict(double dt, double V0, double V1) {
    const Vec2 x = belief_.x;
    const WireState seg = filterModel_.wire();
    // 6.4: the mean by one Dormand-Prince step of 6.18-6.19 per sub-step.
    const auto step = [this](const Vec2& y, const WireState& sg, double h, double va, double vb) {
        const double slope = (vb - va) / h;
        const auto f = [&](double t, const Vec2& z) { return filterModel_.rates(z(0), z(1), sg, va + slope * t); };
        return numerics::dopriStep<2>(f, 0.0, y, h);
    };
    WireState segPrior;
    const Vec2 xPred = filterModel_.propagate(x, dt, V0, V1, step, [](const Vec2&) { return ModelAdjust{}; }, &segPrior);

    // 6.7 / 6.21: A at the posterior and the input of the interval's start.
    const Vec2 f0 = filterModel_.rates(x(0), x(1), seg, V0);
    kf::Mat<2> A;
    A.col(0) = (filterModel_.rates(x(0) + kThesisStepT_C, x(1), seg, V0) - f0) / kThesisStepT_C;
    A.col(1) = (filterModel_.rates(x(0), x(1) + kThesisStepSigma_MPa, seg, V0) - f0) / kThesisStepSigma_MPa;
    const kf::Mat<2> J = numerics::expmSecondOrder<2>(A, dt);  // 6.6

    // 6.22: Jp on the perturbed models (same segment memory).
    kf::MatMN<2, NP> Jp;
    for (int j = 0; j < NP; ++j) {
        const ModelRates r = perturbed_[j].rates(x(0), x(1), seg.status, seg.mem, V0);
        Jp.col(j) = (Vec2(r.dT, r.dsigma) - f0) / eps_[j];
    }

    // 6.12 with 6.14 (Cp from the information so far), per interval.
    Eigen::LLT<kf::Mat<NP>> llt(info_);
    if (llt.info() == Eigen::Success) Cp_ = llt.solve(kf::Mat<NP>::Identity());
    const kf::MatMN<2, NP> JpDt = dt * Jp;
    Q_ = JpDt * Cp_ * JpDt.transpose();
    Q_ += settings_.q * kf::Mat<2>::Identity();

    const kf::Health h = kf::predictLinearized<2>(belief_, xPred, J, Q_, &diag_);  // 6.5
    if (h == kf::Health::Diverged) return h;
    // 6.15 / 6.23-6.25 over the interval.
    S_ = J * S_ + JpDt;
    if (!S_.allFinite()) {
        diag_.report(kf::Health::Diverged, "ekf-varq", "parameter sensitivity became non-finite");
        return kf::Health::Diverged;
    }
    filterModel_.setSegment(segPrior);
    return h;
}

ThesisMeasurement ThesisEkfVarq::correct(double z, double r) {
    ThesisMeasurement m;
    const WireState& seg = filterModel_.wire();
    m.zPred = filterModel_.measurement(belief_.x(0), belief_.x(1), seg);
    if (!std::isfinite(z)) {
        m.health = kf::Health::Skipped;
        return m;
    }
    const Row2 H = filterModel_.measurementJacobian(belief_.x(0), belief_.x(1), m.zPred, seg);  // 6.27
    // Stack this sample's measurement sensitivity into S^T S (6.14).
    const kf::RowVec<NP> sy = H * S_;
    if (sy.allFinite() && r > 0) info_ += sy.transpose() * sy / r;
    const kf::ScalarUpdate<2> u = kf::updateScalar<2>(belief_, z, m.zPred, H, r, &diag_);
    m.take(u);
    return m;
}

} // namespace sma::est
