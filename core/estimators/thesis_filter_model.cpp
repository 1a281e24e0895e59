#include "estimators/thesis_filter_model.h"

#include "filters/kalman_update.h"

#include <algorithm>
#include <cmath>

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
    const Transformation was = wire_.status;
    const double Tprev = wire_.T - a.dTtr_C, sigmaPrev = wire_.sigma;  // the last posterior
    wire_.T = T;
    wire_.sigma = sigma;
    model_.commitFractions(wire_, a);  // xi, xiS of the posterior (2.35-2.36 closed forms)
    model_.beginStep(wire_, V, a);     // zone + memory rule for the next interval (2.7, 6.2.1)
    if (was == Transformation::Passive) enterAtStripEdge(wire_, Tprev, sigmaPrev, a);
}

void ThesisFilterModel::enterAtStripEdge(WireState& w, double Tprev, double sigmaPrev, const ModelAdjust& a) const {
    // A zone entered from a passive posterior before its strip's near edge (Ms forward, As
    // reverse) began where the wire crossed that edge inside the last interval, not at this
    // posterior: the segment's base point (2.7.2 (c)) goes onto the edge at the posterior's sigma,
    // and its constants xi_j, xiS_j are those whose closed forms (2.22-2.23, 2.27-2.28) pass
    // through the posterior's fractions at the posterior's Z, so xi does not jump ahead of T and
    // sigma. Taken at the posterior, the base point moved by one step's change of theta with the
    // step the entry fell on: a discontinuity that a rounding-size difference of the state flipped
    // (0.15 mm of stroke over the zone between the board's filter and this one); at the edge the
    // segment is continuous in the state, to O(Z^2) of the step's entry (docs/decisions.md 75).
    const SmaMaterial& m = model_.material();
    PhaseMemory& j = w.mem;
    const double Tm = w.T - a.dTtr_C, pi = 3.14159265358979323846;
    if (w.status == Transformation::Forward && model_.diagram().thetaM(Tprev, sigmaPrev) > m.Ms) {
        // The posterior keeps its fractions: the segment's constants are those whose curves
        // (2.22-2.23) pass through them at this point's Z (no jump of xi ahead of T and sigma).
        const double Z = std::clamp((m.Ms - model_.diagram().thetaM(Tm, w.sigma)) / (m.Ms - m.Mf), 0.0, 1.0);
        const double g = 0.5 * (1.0 - std::cos(pi * Z));
        j.T_j = m.Ms + j.sigma_j / m.CM;  // thetaM of the base point = Ms
        if (g < 1.0) {  // else on the far edge (the strip crossed in one interval): the zone's end
            const double xiP = model_.kinetics().xiPrime(w.sigma);
            j.xi_j = (w.xi - g) / (1.0 - g);
            j.xiS_j = (w.xiS - xiP * g) / (1.0 - g);
        }
    } else if (w.status == Transformation::Reverse && model_.diagram().thetaA(Tprev, sigmaPrev) < m.As) {
        const double Z = std::clamp((model_.diagram().thetaA(Tm, w.sigma) - m.As) / (m.Af - m.As), 0.0, 1.0);
        const double h = 0.5 * (1.0 + std::cos(pi * Z));
        j.T_j = m.As + j.sigma_j / m.CA;  // thetaA = As
        if (h > 0.0) {
            j.xi_j = w.xi / h;  // 2.27-2.28 through the posterior's fractions
            j.xiS_j = w.xiS / h;
        }
    } else {
        return;
    }
    model_.commitFractions(w, a);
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
