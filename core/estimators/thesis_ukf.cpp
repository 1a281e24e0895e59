#include "estimators/thesis_ukf.h"

#include "filters/kalman_unscented.h"

namespace sma::est {

ThesisUkf::ThesisUkf(const SmaModel& model, const EstimatorSettings& settings)
    : ThesisFilterBase<2>(model, settings), scheme_(kf::SigmaScheme::thesis(kKappa)) {
    reset();
}

kf::Health ThesisUkf::predict(double dt, double V0, double V1) {
    havePropagated_ = false;
    // 5.25: x_k = x_{k-1} + dt phi(x_{k-1}, V(t_{k-1})), per sub-step.
    const auto euler = [this](const Vec2& y, const WireState& seg, double h, double va, double) {
        return Vec2(y + h * filterModel_.rates(y(0), y(1), seg, va));
    };
    const auto noAdjust = [](const Vec2&) { return ModelAdjust{}; };
    // The mean's own trajectory decides the segment the prior belongs to; with one sub-step
    // that is the posterior's segment (the centre point X0 = x+ follows the same path).
    const bool several = thesisSubsteps(dt) > 1;
    WireState segPrior = filterModel_.wire();
    if (several) filterModel_.propagate(belief_.x, dt, V0, V1, euler, noAdjust, &segPrior);
    const auto f = [&](const Vec2& x) { return filterModel_.propagate(x, dt, V0, V1, euler, noAdjust); };
    const kf::Mat<2> Q = settings_.q * kf::Mat<2>::Identity();
    const kf::Health h = kf::unscentedPredict<2>(belief_, f, Q, scheme_, &propagated_, &diag_);  // 5.4-5.8
    if (h == kf::Health::Diverged) return h;
    havePropagated_ = !settings_.regenerateSigmaPoints;
    if (several) filterModel_.setSegment(segPrior);
    return h;
}

ThesisMeasurement ThesisUkf::correct(double z, double r) {
    const WireState& seg = filterModel_.wire();
    const auto gamma = [&](const Vec2& x) { return filterModel_.measurement(x(0), x(1), seg); };  // 5.28
    kf::ScalarUpdate<2> u;
    if (havePropagated_) {
        u = kf::unscentedUpdateScalar<2, 5>(belief_, propagated_, z, gamma, r, &diag_);  // thesis reuse
    } else {
        u = kf::unscentedUpdateScalar<2>(belief_, z, gamma, r, scheme_, &diag_);  // 5.9 regenerated
    }
    havePropagated_ = false;
    ThesisMeasurement m;
    m.zPred = u.zPred;
    m.take(u);
    return m;
}

} // namespace sma::est
