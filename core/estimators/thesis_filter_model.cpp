#include "estimators/thesis_filter_model.h"

#include "filters/kalman_update.h"

namespace sma::est {

ThesisFilterModel::ThesisFilterModel(const SmaModel& model) : model_(model) { reset(); }

void ThesisFilterModel::reset() {
    // Initial state of the parameter set (thesis 3.6.1.3: sigma0 80 MPa, T0 26 °C, xi0 1,
    // xiS0 0.71), passive, with the segment memory at the start.
    wire_ = model_.initialState();
    sigma0_ = wire_.sigma;
    delta0_ = model_.displacementAbs(sigma0_);
}

Row2 ThesisFilterModel::measurementJacobian(double T, double sigma, double z0, const WireState& seg,
                                            const ModelAdjust& a) const {
    // 3.54: one-sided differences of Gamma in T and in sigma (fractions of the same segment).
    Row2 H;
    H(0) = (measurement(T + kThesisStepT_C, sigma, seg, a) - z0) / kThesisStepT_C;
    H(1) = (measurement(T, sigma + kThesisStepSigma_MPa, seg, a) - z0) / kThesisStepSigma_MPa;
    return H;
}

void ThesisFilterModel::commitPosterior(double T, double sigma, double V, const ModelAdjust& a) {
    wire_.T = T;
    wire_.sigma = sigma;
    model_.commitFractions(wire_, a);  // xi, xiS of the posterior (2.35-2.36 closed forms)
    model_.beginStep(wire_, V, a);     // zone + memory rule for the next interval (2.7, 6.2.1)
}

ThesisMeasurement thesisEkfUpdate(kf::Gaussian<2>& g, const ThesisFilterModel& fm, double z, double r,
                                  kf::FilterDiagnostics* diag) {
    ThesisMeasurement m;
    const WireState& seg = fm.wire();
    m.zPred = fm.measurement(g.x(0), g.x(1), seg);
    if (!std::isfinite(z)) {
        m.health = kf::Health::Skipped;
        return m;
    }
    const Row2 H = fm.measurementJacobian(g.x(0), g.x(1), m.zPred, seg);
    const kf::ScalarUpdate<2> u = kf::updateScalar<2>(g, z, m.zPred, H, r, diag);
    m.take(u);
    return m;
}

} // namespace sma::est
