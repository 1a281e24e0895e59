#include "estimators/thesis_ekf_explicit.h"

#include "filters/kalman_update.h"
#include "numerics/runge_kutta.h"

namespace sma::est {

ThesisEkfExplicit::ThesisEkfExplicit(const SmaModel& model, const EstimatorSettings& settings,
                                     const ExplicitEkfOptions& options)
    : ThesisFilterBase<2>(model, settings), options_(options) {
    reset();
}

Vec2 ThesisEkfExplicit::eta(const Vec2& x, double dt, double V0, double V1, WireState* segOut) const {
    const auto step = [this](const Vec2& y, const WireState& seg, double h, double va, double vb) {
        const double slope = (vb - va) / h;
        const auto f = [&](double t, const Vec2& z) { return filterModel_.rates(z(0), z(1), seg, va + slope * t); };
        return numerics::dopriStep<2>(f, 0.0, y, h);
    };
    return filterModel_.propagate(x, dt, V0, V1, step, [](const Vec2&) { return ModelAdjust{}; }, segOut);
}

kf::Health ThesisEkfExplicit::predict(double dt, double V0, double V1) {
    WireState segPrior;
    const Vec2 x = belief_.x;
    const Vec2 xPred = eta(x, dt, V0, V1, &segPrior);
    kf::Mat<2> J;
    if (options_.finiteDifferenceJacobian) {
        // 3.51-3.52 with the previous *state* perturbed (slip 9).
        Vec2 xp = x;
        xp(0) += kThesisStepT_C;
        J.col(0) = (eta(xp, dt, V0, V1) - xPred) / kThesisStepT_C;
        xp = x;
        xp(1) += kThesisStepSigma_MPa;
        J.col(1) = (eta(xp, dt, V0, V1) - xPred) / kThesisStepSigma_MPa;
    } else {
        // A = df/dx at the posterior (forward differences), J = R_DP(A dt): the DP step of
        // Y' = A Y from Y = I, evaluated as its stability polynomial.
        const WireState& seg = filterModel_.wire();
        const Vec2 f0 = filterModel_.rates(x(0), x(1), seg, V0);
        kf::Mat<2> A;
        A.col(0) = (filterModel_.rates(x(0) + kThesisStepT_C, x(1), seg, V0) - f0) / kThesisStepT_C;
        A.col(1) = (filterModel_.rates(x(0), x(1) + kThesisStepSigma_MPa, seg, V0) - f0) / kThesisStepSigma_MPa;
        const kf::Mat<2> Z = A * dt;
        // Horner: I + Z (I + Z/2 (I + Z/3 (I + Z/4 (I + Z/5 (I + Z/5))))); the last factor
        // gives Z^6/600 = Z^6/(120*5), the DP5 stability polynomial's sixth-order term.
        const kf::Mat<2> I = kf::Mat<2>::Identity();
        kf::Mat<2> R = I + Z / 5.0;
        R = I + (Z / 5.0) * R;
        R = I + (Z / 4.0) * R;
        R = I + (Z / 3.0) * R;
        R = I + (Z / 2.0) * R;
        J = I + Z * R;
    }
    const kf::Mat<2> Q = settings_.q * kf::Mat<2>::Identity();
    const kf::Health h = kf::predictLinearized<2>(belief_, xPred, J, Q, &diag_);
    if (h != kf::Health::Diverged) filterModel_.setSegment(segPrior);
    return h;
}

ThesisMeasurement ThesisEkfExplicit::correct(double z, double r) { return thesisEkfUpdate(belief_, filterModel_, z, r, &diag_); }

} // namespace sma::est
