#include "estimators/thesis_ekf_aug.h"

#include <algorithm>
#include <cmath>

#include "filters/kalman_update.h"
#include "numerics/matrix_exponential.h"
#include "numerics/runge_kutta.h"

namespace sma::est {

namespace {
constexpr double kStepAlpha1 = 1e-6;  // 1/°C
constexpr double kStepAlpha2 = 1e-5;
constexpr double kStepW = 1e-5;
constexpr double kCurvatureGateP_T = 5e-2;  // °C²: the board's (fw_ekf.cpp), docs/decisions.md 80
using Vec4 = kf::Vec<4>;
using Mat4 = kf::Mat<4>;
} // namespace

ThesisEkfAug::ThesisEkfAug(const SmaModel& model, const EstimatorSettings& settings, const AugPrior& prior)
    : ThesisFilterBase<4>(model, settings), prior_(prior) {
    T0_ = filterModel_.ambient();
    reset();
}

void ThesisEkfAug::resetExtra() {
    belief_.x(2) = 0.0;
    belief_.x(3) = 0.0;
    belief_.P(2, 2) = prior_.alpha1_sd * prior_.alpha1_sd;
    belief_.P(3, 3) = prior_.alpha2_sd * prior_.alpha2_sd;
}

void ThesisEkfAug::clampExtra() {
    // A safety net, not part of 6.5: a wild update must not take the parameters where the
    // scales mean nothing (adjust() also floors both scales at minScale).
    belief_.x(2) = std::clamp(belief_.x(2), -1e-2, 1e-2);
    belief_.x(3) = std::clamp(belief_.x(3), -0.9, 2.0);
}

void ThesisEkfAug::fillParams(Estimate& e) const {
    e.nParams = 2;
    e.params = {};
    e.params[0] = belief_.x(2);
    e.params[1] = belief_.x(3);
    e.paramsSd = noParamValues();
    e.paramsSd[0] = std::sqrt(std::max(0.0, belief_.P(2, 2)));
    e.paramsSd[1] = std::sqrt(std::max(0.0, belief_.P(3, 3)));
}

ModelAdjust ThesisEkfAug::adjust(double T, double alpha1, double alpha2, double wT) const {
    ModelAdjust a;
    a.hScale = std::max(prior_.minScale, 1.0 + alpha1 * (T - T0_) + wT);  // 6.33
    a.cvScale = std::max(prior_.minScale, 1.0 + alpha2 + wT);            // 6.34
    return a;
}

kf::Vec<2> ThesisEkfAug::rates(double T, double sigma, double alpha1, double alpha2, const WireState& seg,
                               double V, double wT) const {
    return filterModel_.rates(T, sigma, seg, V, adjust(T, alpha1, alpha2, wT));
}

kf::Health ThesisEkfAug::predict(double dt, double V0, double V1) {
    const Vec4 x = belief_.x;
    const WireState seg = filterModel_.wire();
    const auto step = [this](const Vec4& y, const WireState& sg, double h, double va, double vb) {
        const double slope = (vb - va) / h;
        const auto f = [&](double t, const Vec2& z) { return rates(z(0), z(1), y(2), y(3), sg, va + slope * t); };
        Vec4 out = y;
        out.head<2>() = numerics::dopriStep<2>(f, 0.0, Vec2(y.head<2>()), h);
        return out;
    };
    WireState segPrior;
    const Vec4 xPred = filterModel_.propagate(x, dt, V0, V1, step, [this](const Vec4& y) { return adjustOf(y); }, &segPrior);

    // 6.41: A at the posterior (the alpha rows are zero: 6.38-6.39).
    const Vec2 f0 = rates(x(0), x(1), x(2), x(3), seg, V0);
    Mat4 A = Mat4::Zero();
    A.block<2, 1>(0, 0) = (rates(x(0) + kThesisStepT_C, x(1), x(2), x(3), seg, V0) - f0) / kThesisStepT_C;
    A.block<2, 1>(0, 1) = (rates(x(0), x(1) + kThesisStepSigma_MPa, x(2), x(3), seg, V0) - f0) / kThesisStepSigma_MPa;
    A.block<2, 1>(0, 2) = (rates(x(0), x(1), x(2) + kStepAlpha1, x(3), seg, V0) - f0) / kStepAlpha1;
    A.block<2, 1>(0, 3) = (rates(x(0), x(1), x(2), x(3) + kStepAlpha2, seg, V0) - f0) / kStepAlpha2;
    const Mat4 J = numerics::expmSecondOrder<4>(A, dt);  // 6.30

    // 6.42 and 6.31.
    Mat4 Lambda = Mat4::Zero();
    Lambda.block<2, 1>(0, 0) = (rates(x(0), x(1), x(2), x(3), seg, V0, kStepW) - f0) / kStepW;
    Lambda(1, 1) = 1.0;
    Lambda(2, 2) = 1.0;
    Lambda(3, 3) = 1.0;
    const Mat4 Jw = Lambda * dt;
    const Mat4 Qw = Jw * (settings_.q * Mat4::Identity()) * Jw.transpose();  // 6.29's second term

    const kf::Health h = kf::predictLinearized<4>(belief_, xPred, J, Qw, &diag_);
    if (h == kf::Health::Diverged) return h;
    filterModel_.setSegment(segPrior);
    return h;
}

ThesisMeasurement ThesisEkfAug::correct(double z, double r) {
    ThesisMeasurement m;
    const WireState& seg = filterModel_.wire();
    const ModelAdjust a = adjustOf(belief_.x);
    m.zPred = filterModel_.measurement(belief_.x(0), belief_.x(1), seg, a);
    if (!std::isfinite(z)) {
        m.health = kf::Health::Skipped;
        return m;
    }
    const Row2 H2 = filterModel_.measurementJacobian(belief_.x(0), belief_.x(1), m.zPred, seg, a);
    kf::RowVec<4> H = kf::RowVec<4>::Zero();
    H.head<2>() = H2;
    // The on-board form (AugPrior::zoneCurvature): r with Gamma's curvature over the prior's 2-sd
    // span of Z (the second-order EKF's term of S, zoneCurvatureVariance, at twice the prior's sd):
    // at a zone's first steps after a passive phase (P_T ~ 1 °C²) it bounds the gain one sample has
    // on T. Under kCurvatureGateP_T it is < ~4 % of r and not taken, as on the board (fw_ekf.cpp;
    // docs/decisions.md 80).
    double rc = r;
    if (prior_.zoneCurvature && belief_.P(0, 0) > kCurvatureGateP_T) {
        const kf::Mat<2> Pss = belief_.P.topLeftCorner<2, 2>();
        rc += 16.0 * filterModel_.zoneCurvatureVariance(belief_.x(0), belief_.x(1), Pss, seg, a);
    }
    const kf::ScalarUpdate<4> u = kf::updateScalar<4>(belief_, z, m.zPred, H, rc, &diag_);
    m.take(u);
    return m;
}

} // namespace sma::est
