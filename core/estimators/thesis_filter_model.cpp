#include "estimators/thesis_filter_model.h"

#include "filters/kalman_update.h"

#include <cmath>
#include <numbers>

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

double ThesisFilterModel::zoneCurvatureVariance(double T, double sigma, const kf::Mat<2>& Pss, const WireState& seg,
                                                const ModelAdjust& a) const {
    if (seg.status == Transformation::Passive) return 0.0;
    const PhaseFractions f = model_.fractions(T, sigma, seg.status, seg.mem, a);
    if (!(f.Z > 0.0 && f.Z < 1.0)) return 0.0;
    const PhaseMemory& j = seg.mem;
    const bool fwd = seg.status == Transformation::Forward;
    // grad Z (A.3 and its reverse form, divided by sin phi: the kinetics' own), and d2xi/dZ2 of
    // 2.22 / 2.27.
    const double vT = f.dZdT, vS = f.dZdS;
    constexpr double pi = std::numbers::pi;
    const double bend = 0.5 * pi * pi * std::cos(pi * f.Z);
    const double xiZZ = fwd ? (1.0 - j.xi_j) * bend : -j.xi_j * bend;
    // dR/dxi: R is affine in xi for the mixture rule (3.43); a forward difference for 6.35.
    const double dxi = 1e-6;
    const double dRdXi = (model_.wireResistance(T, sigma, f.xi + dxi, seg.status, j, a) -
                          model_.wireResistance(T, sigma, f.xi, seg.status, j, a)) / dxi;
    const double varZ = vT * vT * Pss(0, 0) + 2.0 * vT * vS * Pss(0, 1) + vS * vS * Pss(1, 1);
    const double k = dRdXi * xiZZ * varZ;
    return 0.5 * k * k;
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
