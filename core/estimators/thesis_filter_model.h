#pragma once
// What the five thesis estimators (ekf-implicit, ekf-explicit, ukf, ekf-varq, ekf-aug)
// share: the wire model seen through the state [T, sigma] (3.46 / 5.17), the process and
// measurement functions, the posterior bookkeeping of the martensite fractions and the
// segment memory, and the per-sample skeleton of a step.
//
//  * Process function: the rate equations 3.57-3.58 / 5.18-5.19 in their consistent form
//    (docs/thesis-errata.md slips 6 and 8: SmaModel::rates), with the zone status and the segment
//    memory frozen over the step at the values the last posterior set (3.6: "the martensite
//    volume fractions are completely known at the previous instant").
//  * Measurement function Gamma (3.50 / 5.28): the resistance at the terminals, with xi from
//    the closed-form kinetics of the current segment at the a-priori (T, sigma).
//  * After every posterior (5.4.1, 6.2.1): xi and xiS from the closed forms at the posterior,
//    then the zone is classified at the posterior with the voltage at t_k and the memory is
//    reset when the status changes and at every passive step (SmaModel::beginStep, which
//    picks the separated or the overlapped zone algorithm the parameter set calls for).
//  * Sample spacing: every step integrates over the actual dt. An interval longer than
//    kThesisMaxStep_s (the thesis's 0.01 s, 3.6.1.3) is split into equal sub-steps; the
//    voltage is linear between samples (like the plant and openloop) and the zone is
//    re-classified on a copy of the wire at each internal sub-step boundary, so a long gap
//    in the data does not freeze a zone for its whole length. At 100 Hz there is one step.
//    Where an integrator needs the voltage at one instant it says which: Dormand-Prince
//    (ekf-explicit, ekf-varq, ekf-aug) follows the linear voltage through its stages, the
//    ukf's Euler step takes it at the start of the interval, the implicit step at the end.
//  * Divergence: a non-finite time or voltage, a step the Kalman machinery rejects, or a
//    state outside the physical range (plausible()) marks the filter diverged; it then
//    holds its last good estimate (never NaN) and says so until reset().
#include <algorithm>
#include <cmath>

#include "estimators/estimator.h"
#include "filters/kalman_types.h"
#include "filters/kalman_update.h"
#include "model/sma_model.h"

namespace sma::est {

using Vec2 = kf::Vec<2>;     // [T °C, sigma MPa]
using Row2 = kf::RowVec<2>;

// Longest single integration step inside one sample interval, s (the thesis's dt).
inline constexpr double kThesisMaxStep_s = 0.01;
// Initial covariance of [T, sigma]: the run starts at the parameter set's rest state, known
// to about 0.1 °C and 0.1 MPa (the thesis does not state P0).
inline constexpr double kThesisP0_T = 1e-2;      // °C²
inline constexpr double kThesisP0_sigma = 1e-2;  // MPa²
// Finite-difference steps for the numerical Jacobians (3.52, 3.54): well above round-off
// for T ~ 1e2 °C and sigma ~ 1e2 MPa, well below the scale of any kink of the kinetics.
inline constexpr double kThesisStepT_C = 1e-4;
inline constexpr double kThesisStepSigma_MPa = 1e-3;

// Most sub-steps per interval (100 s of data at 10 ms): bounds the work of one step when a
// timestamp jumps; longer gaps get longer sub-steps (and, if that makes an explicit
// integrator blow up, the plausibility check reports divergence).
inline constexpr int kThesisMaxSubsteps = 10000;

// Number of sub-steps for an interval dt (5 % slack so that a jittered 100 Hz clock does
// not double the work).
inline int thesisSubsteps(double dt) {
    const double n = std::ceil(dt / kThesisMaxStep_s - 0.05);
    // !(n >= 1): NaN too, before any conversion.
    return !(n >= 1.0) ? 1 : n > kThesisMaxSubsteps ? kThesisMaxSubsteps : static_cast<int>(n);
}

class ThesisFilterModel {
public:
    explicit ThesisFilterModel(const SmaModel& model);

    const SmaModel& model() const { return model_; }
    // The posterior mean as a wire: zone status, segment memory and fractions.
    const WireState& wire() const { return wire_; }
    void setSegment(const WireState& w) { wire_ = w; }
    void reset();
    double sigmaStart() const { return sigma0_; }
    double ambient() const { return model_.heat().ambient(); }

    // [dT/dt, dsigma/dt] at x for the status and memory of seg (3.57-3.58, slips 6 and 8).
    Vec2 rates(double T, double sigma, const WireState& seg, double V, const ModelAdjust& a = {}) const {
        const ModelRates r = model_.rates(T, sigma, seg.status, seg.mem, V, a);
        return Vec2(r.dT, r.dsigma);
    }
    // Gamma (3.50 / 5.28): resistance at the terminals for the segment's fractions.
    double measurement(double T, double sigma, const WireState& seg, const ModelAdjust& a = {}) const {
        return model_.measuredResistanceAt(T, sigma, seg.status, seg.mem, a);
    }
    // H by forward differences (3.53-3.54), given z0 = Gamma(T, sigma).
    Row2 measurementJacobian(double T, double sigma, double z0, const WireState& seg,
                             const ModelAdjust& a = {}) const;
    // Gamma's curvature over the prior's spread of Z, as a measurement variance: inside a zone
    // Gamma = R(xi(Z)) with Z linear in (T, sigma) (A.2, A.14) and xi's closed form bending as
    // cos pi Z (2.22, 2.27), so its Hessian is kappa v v^T, v = grad Z, kappa = dR/dxi d2xi/dZ2,
    // and the second-order EKF's S gains 1/2 tr(G P G P) = 1/2 (kappa v^T P v)^2. Where a zone
    // starts (Z ~ 0) xi's slope is ~0 but its curvature is not: an EKF linearised there on a
    // wide P_T (ekf-aug's, ~1 C^2 after a passive phase) reads the noise of one sample as a jump
    // of T of ~1 C, and two filters a rounding apart in Z read it differently (docs/decisions.md 80).
    // 0 passive and outside (0, 1). Pss: the [T, sigma] block of P.
    double zoneCurvatureVariance(double T, double sigma, const kf::Mat<2>& Pss, const WireState& seg,
                                 const ModelAdjust& a = {}) const;

    // Integrates the first two components (T, sigma) of x over dt with the voltage linear
    // from V0 to V1, in thesisSubsteps(dt) steps of step(x, seg, h, Va, Vb) -> x. The first
    // sub-step uses the posterior's segment; later ones re-classify a copy at their start
    // (adjOf(x) gives the model adjustment there). segOut, if given, receives the segment in
    // effect at the end (the one the measurement at t_k must use). No allocation.
    template <class VecT, class Step, class AdjFn>
    VecT propagate(const VecT& x0, double dt, double V0, double V1, Step&& step, AdjFn&& adjOf,
                   WireState* segOut = nullptr) const {
        const int n = thesisSubsteps(dt);
        const double h = dt / n;
        VecT x = x0;
        WireState seg = wire_;
        for (int i = 0; i < n; ++i) {
            const double va = V0 + (V1 - V0) * (double(i) / n);
            const double vb = V0 + (V1 - V0) * (double(i + 1) / n);
            if (i > 0) {
                const ModelAdjust a = adjOf(x);
                seg.T = x(0);
                seg.sigma = x(1);
                model_.commitFractions(seg, a);
                model_.beginStep(seg, va, a);
            }
            x = step(static_cast<const VecT&>(x), static_cast<const WireState&>(seg), h, va, vb);
        }
        if (segOut != nullptr) *segOut = seg;
        return x;
    }

    // The posterior bookkeeping of 5.4.1 / 6.2.1 (see the file comment); V is the voltage at
    // the posterior's instant, i.e. at the start of the next interval.
    void commitPosterior(double T, double sigma, double V, const ModelAdjust& a = {});

    // Physical range of the state: outside it the filter has diverged.
    static bool plausible(double T, double sigma) {
        return std::isfinite(T) && std::isfinite(sigma) && T > -100.0 && T < 1000.0 && sigma > -2000.0 &&
               sigma < 5000.0;
    }
    static bool plausibleVariance(double v) { return std::isfinite(v) && v >= 0.0 && v < 1e12; }

    // Displacement relative to the start (the laser is zeroed there, 4.1) and d delta/d sigma.
    double displacement(double sigma) const { return model_.displacementAbs(sigma) - delta0_; }
    double dDisplacement(double sigma) const { return model_.dDisplacement(sigma); }

private:
    SmaModel model_;
    WireState wire_;
    double sigma0_ = 0, delta0_ = 0;
};

// Outcome of a measurement update, as the estimators report it.
struct ThesisMeasurement {
    double zPred = 0, innovation = 0, S = 0, nis = 0;
    kf::Health health = kf::Health::Ok;

    // The figures of a scalar Kalman update (the predicted measurement is set by the caller: the
    // EKFs predict it from the model, the UKF from its points).
    template <int N> void take(const kf::ScalarUpdate<N>& u) {
        innovation = u.innovation;
        S = u.S;
        nis = u.nis;
        health = u.health;
    }
};

// EKF measurement update of [T, sigma] (3.8-3.10, Joseph form), Gamma and H (3.50, 3.53-3.54)
// at the prior with the fm's current segment. Non-finite z: prediction only (Skipped).
ThesisMeasurement thesisEkfUpdate(kf::Gaussian<2>& g, const ThesisFilterModel& fm, double z, double r,
                                  kf::FilterDiagnostics* diag);

// The per-sample skeleton shared by the five variants (N = state size, T and sigma first).
// Derived classes implement the time update (predict) and the measurement update (correct)
// on belief_; the base does the time bookkeeping, divergence handling, the posterior fractions
// and memory, and the Estimate.
template <int N>
class ThesisFilterBase : public Estimator {
public:
    void reset() override {
        filterModel_.reset();
        belief_.x.setZero();
        belief_.x(0) = filterModel_.wire().T;
        belief_.x(1) = filterModel_.wire().sigma;
        belief_.P.setZero();
        belief_.P(0, 0) = kThesisP0_T;
        belief_.P(1, 1) = kThesisP0_sigma;
        resetExtra();
        diag_.clear();
        started_ = false;
        diverged_ = false;
        lastT_ = 0;
        lastV_ = 0;
        estimate_ = Estimate{};
        fillEstimate(0.0, ThesisMeasurement{}, filterModel_.wire().status);
        estimate_.health = kf::Health::Ok;
    }

    const Estimate& step(const Sample& s) final {
        if (diverged_) return holdDiverged(s);
        if (!std::isfinite(s.t_s) || !std::isfinite(s.V_sma_V))
            return markDiverged(s, "thesis step", "non-finite time or voltage");
        const kf::Gaussian<N> posterior = belief_;
        const WireState segBefore = filterModel_.wire();
        const Transformation zone = segBefore.status;
        kf::Health health = kf::Health::Ok;
        if (started_) {
            const double dt = s.t_s - lastT_;
            if (dt > 0) {
                health = predict(dt, lastV_, s.V_sma_V);
                if (health == kf::Health::Diverged || !stateOk())
                    return undoAndDiverge(s, posterior, segBefore, "thesis time update", "prior diverged");
            }
        }
        const ThesisMeasurement m = correct(s.R_meas_ohm, measurementVariance(s, settings_));
        if (m.health == kf::Health::Diverged || !stateOk())
            return undoAndDiverge(s, posterior, segBefore, "thesis measurement update", "posterior diverged");
        lastT_ = started_ ? std::max(lastT_, s.t_s) : s.t_s;
        started_ = true;
        lastV_ = s.V_sma_V;
        clampExtra();
        filterModel_.commitPosterior(belief_.x(0), belief_.x(1), s.V_sma_V, adjustOf(belief_.x));
        fillEstimate(s.t_s, m, zone);
        estimate_.health = kf::worse(health, m.health);
        return estimate_;
    }

protected:
    ThesisFilterBase(const SmaModel& model, const EstimatorSettings& settings) : filterModel_(model), settings_(settings) {}

    // Time update from the posterior at t_{k-1} to the prior at t_k over dt > 0, voltage
    // linear from V0 to V1. Must leave filterModel_'s segment at the one the prior belongs to.
    virtual kf::Health predict(double dt, double V0, double V1) = 0;
    // Measurement update with z of variance r (non-finite z: prediction only, health Skipped).
    virtual ThesisMeasurement correct(double z, double r) = 0;
    // Model adjustment a state stands for (ekf-aug: h and Cv scales).
    virtual ModelAdjust adjustOf(const kf::Vec<N>&) const { return {}; }
    virtual void resetExtra() {}
    virtual void clampExtra() {}
    virtual void fillParams(Estimate&) const {}

    ThesisFilterModel filterModel_;
    EstimatorSettings settings_;
    kf::Gaussian<N> belief_;
    Estimate estimate_;

private:
    bool stateOk() const {
        if (!ThesisFilterModel::plausible(belief_.x(0), belief_.x(1)) || !belief_.x.allFinite()) return false;
        for (int i = 0; i < N; ++i)
            if (!ThesisFilterModel::plausibleVariance(belief_.P(i, i))) return false;
        return belief_.P.allFinite();
    }
    void fillEstimate(double t, const ThesisMeasurement& m, Transformation zone) {
        const WireState& w = filterModel_.wire();
        estimate_.t_s = t;
        estimate_.T_C = belief_.x(0);
        estimate_.sigma_MPa = belief_.x(1);
        estimate_.xi = w.xi;
        estimate_.xiS = w.xiS;
        estimate_.delta_mm = filterModel_.displacement(belief_.x(1));
        estimate_.delta_sd_mm = std::abs(filterModel_.dDisplacement(belief_.x(1))) * std::sqrt(std::max(0.0, belief_.P(1, 1)));
        estimate_.R_pred_ohm = std::isfinite(m.zPred) ? m.zPred : estimate_.R_pred_ohm;
        estimate_.innov_ohm = std::isfinite(m.innovation) ? m.innovation : 0.0;
        estimate_.nis = std::isfinite(m.nis) ? m.nis : 0.0;
        estimate_.P_T = belief_.P(0, 0);
        estimate_.P_sigma = belief_.P(1, 1);
        estimate_.zone = static_cast<int>(zone);
        estimate_.diverged = false;
        fillParams(estimate_);
    }
    const Estimate& undoAndDiverge(const Sample& s, const kf::Gaussian<N>& posterior, const WireState& seg,
                                   const char* stage, const char* what) {
        belief_ = posterior;
        filterModel_.setSegment(seg);
        return markDiverged(s, stage, what);
    }
    const Estimate& markDiverged(const Sample& s, const char* stage, const char* what) {
        // Diverged: say so, hold the last good estimate (it is finite) until reset().
        diverged_ = true;
        diag_.report(kf::Health::Diverged, stage, what);
        return holdDiverged(s);
    }
    const Estimate& holdDiverged(const Sample& s) {
        if (std::isfinite(s.t_s)) estimate_.t_s = s.t_s;
        estimate_.diverged = true;
        estimate_.health = kf::Health::Diverged;
        estimate_.innov_ohm = 0;
        estimate_.nis = 0;
        return estimate_;
    }

    double lastT_ = 0, lastV_ = 0;
    bool started_ = false;
    bool diverged_ = false;
};

} // namespace sma::est
