#pragma once
// One hypothesis of the "selfsense" estimator (selfsense_estimator.h; design:
// docs/selfsense-estimator.md): an unscented filter on the constitutive manifold.
//
// The thesis filters carry [T, sigma] as free states. Their corrections move sigma
// independently of T, which breaks the constitutive law (the invariant C drifts), and
// under parameter error they do worse than the bare model. Here instead:
//  * the mechanical state stays on the constitutive manifold: sigma is not a state but the
//    root of sigma = D(xi)(eps(sigma) - eps_l xiS) + Theta (T - T0) + C(s), with C fixed by
//    the known initial state (B.1 integrated; docs/thesis-errata.md "Consistent equation set");
//  * the uncertain parameters are states: ln of an h scale, ln of a Cv scale, a common
//    shift of As/Af/Ms/Mf, a series-resistance offset and ln of a bias stiffness scale, each
//    a slow random walk around a prior. They are learned where the resistance carries
//    information (transformations) and stay put where it does not (passive zones, where
//    their covariance only grows by the tiny drift);
//  * an unscented filter propagates the heat balance of each sigma point through the zone
//    switches; the segment memory and the zone status follow the posterior mean.
// State x = [T, lnAh, lnAc, dTtr, Rs, lnKs]; N = 6, 13 sigma points, no heap allocation.
#include <array>

#include "estimators/estimator.h"
#include "filters/sigma_points.h"
#include "model/parameter_uncertainty.h"

namespace sma::est {

// The parameter spreads default to the parameter set's (ParameterUncertainty, one place);
// SelfsenseOptions sets them from the set in use. The drifts below are a standalone
// filter's defaults, not the selfsense hypotheses' values: SelfsenseOptions
// (selfsense_estimator.cpp) sets qT, qLnAh, qLnAc and qTBoost per hypothesis (A: 1e-4, 1e-8,
// 1e-8, 0.5; docs/decisions.md, entries 5 and 8) and keeps the other fields as given here.
struct ManifoldPriors {
    double T_sd_C = 0.5;
    double lnAh_sd = ParameterUncertainty{}.h_rel_sd;    // h within about ±20 %
    double lnAh_mean = 0.0;    // prior mean of ln a_h (off 0 for one term of a Gaussian sum)
    double lnKs_mean = 0.0;    // prior mean of ln s_K (off 0 for one term of a Gaussian sum)
    // Prior means of ln a_c and the temperature shift: 0 in selfsense; the smoother's second pass
    // re-centres a hypothesis on them (smoother_estimator.h).
    double lnAc_mean = 0.0, dTtr_mean_C = 0.0;
    double lnAc_sd = ParameterUncertainty{}.Cv_rel_sd;   // Cv within about ±10 %
    // Transformation temperatures within about ±3.5 °C. Before the first transformation only
    // T - dTtr matters and nothing in R shows it; a wider prior lets the "not yet" evidence
    // (no R drop while some sigma points predict one) walk the mean further from the start
    // line, which is then found late (max errors at the first onset; docs/decisions.md, entry 18).
    double dTtr_sd_C = ParameterUncertainty{}.transformation_T_sd_C;
    double Rs_sd_ohm = ParameterUncertainty{}.R_series_sd_ohm;   // leads/contacts
    double lnKs_sd = ParameterUncertainty{}.stiffness_rel_sd;    // bias stiffness as calibrated
    // Random-walk drift of each state per second (variance rate).
    double qT = 0.02;          // °C^2/s: heat-balance model error
    double qLnAh = 1e-6, qLnAc = 1e-6, qdTtr = 1e-4, qRs = 1e-6, qLnKs = 1e-7;
    // Model-error floor added to the displacement band (documented in the design note).
    double deltaFloor_mm = 0.01;
    // Through a passive stretch the band keeps at least the variance it had when the last
    // transformation ended: the fractions it left are frozen, and so is their error.
    bool holdTransformationBand = true;
    // Freeze h, Cv, the temperature shift and Ks outside the transformation zones.
    bool freezeInPassive = false;
    // Report the displacement (and stress) as the unscented estimate of the output itself,
    // E[delta | R] ~ mean of the propagated points + Pdz/S * innovation (the estimate the
    // band Pdd - Pdz^2/S belongs to), rather than as the displacement of the posterior-mean
    // wire. They differ at zone switches: when some points have entered a strip and the
    // mean has not, the mean wire still shows no transformation at all.
    bool outputFromPoints = true;
    // Innovation-driven temperature drift: when the innovations run biased for a while (an
    // exponential average m of nu/sqrt(S) over ~1/boostRate samples), the heat balance is off
    // in a way the learned parameters do not cover, and T gets qTBoost x clamp((|m| - thr) /
    // thr, 0, 1) more drift until the predictions agree again. With consistent innovations m
    // has an sd of sqrt(rate / (2 - rate)) = 0.16, so the default threshold (0.5, 3 sd) is
    // rarely crossed by noise. 0 = off.
    double qTBoost = 0.0;
    double boostRate = 0.05;
    double boostThreshold = 0.5;
    // > 0: the Cv slot (x[2]) carries a shift of the initial pre-stress sigma0 in MPa instead of
    // ln a_c, with this prior sd (qLnAc its drift; lnAc_sd unused, Cv the set's). The shift enters
    // C (B.1 integrated at sigma0 + shift) and the displacement's zero (delta from the wire's own
    // start). selfsense's hypothesis P (selfsense_estimator.h; docs/decisions.md, entry 68).
    double sigma0Shift_sd_MPa = 0.0;
    bool learnsSigma0() const { return sigma0Shift_sd_MPa > 0; }
    // States that are constants at their prior means (bit i: state i of x, see ManifoldUkf):
    // they keep their prior sd in P but no sigma point moves them, so they are never learned
    // and cost two points fewer each. The filter is the one with all 13 points in the limit of
    // their sd -> 0 (the merged points' weight goes to the centre). selfsense's P holds the
    // parameters it does not learn this way (docs/decisions.md, entries 67 and 68).
    unsigned constantStates = 0;
};

// What the fixed-interval smoother (manifold_smoother.h) needs of one step of a ManifoldUkf:
// the prior and the posterior of the state, the link to the previous step (the cross-covariance
// of its posterior with this prior, from the same sigma points) and the displacement with its
// covariance with the state. Recorded only on request (ManifoldUkf::setRecorder); filtering is
// the same with or without.
struct ManifoldStepRecord {
    static constexpr int N = 6;
    kf::Vec<N> xPred, xFilt;
    kf::Mat<N> PPred, PFilt;
    kf::Mat<N> C;        // Cov(x_{k-1}^+, x_k^-); the identity link (no time passed) when !propagated
    kf::Vec<N> Pxd;      // Cov(x_k^+, delta_k | y_1..k)
    double delta_mm = 0, varDelta = 0;  // the step's output E[delta | y_1..k] and its variance
    bool linked = false;      // false: the first step of a run (nothing before it to smooth into)
    bool propagated = false;  // a time update ran (else the prior is the previous posterior)
    bool valid = true;        // false: the filter had diverged
};

class ManifoldUkf final : public Estimator {
public:
    static constexpr int N = 6;
    // The state's order, x = [T, lnAh, lnAc, dTtr, Rs, lnKs] (ManifoldPriors::constantStates's bits).
    enum StateIndex { kT = 0, kLnAh = 1, kLnAc = 2, kDTtr = 3, kRs = 4, kLnKs = 5 };
    static constexpr unsigned bit(StateIndex i) { return 1u << i; }
    ManifoldUkf(const SmaModel& model, const EstimatorSettings& settings, const ManifoldPriors& priors = {});
    std::string name() const override { return "manifold-ukf"; }
    void reset() override;
    const Estimate& step(const Sample& s) override;
    // Predicted measurement and its variance S = Pzz + r of the last step (NaN R: r only).
    double lastS() const { return lastS_; }
    // Each later step() appends its ManifoldStepRecord to *steps (nullptr: stop recording).
    void setRecorder(std::vector<ManifoldStepRecord>* steps) { recorder_ = steps; }
    double deltaFloor_mm() const { return priors_.deltaFloor_mm; }
    const ManifoldPriors& priors() const { return priors_; }
    // The current belief over x = [T, lnAh, lnAc, dTtr, Rs, lnKs] (the smoother reads the
    // parameters' posterior at the end of the record from it).
    const kf::Gaussian<N>& belief() const { return belief_; }
    // The learned shift of the initial pre-stress and its sd, MPa (0, 0 unless priors().learnsSigma0()).
    double sigma0Shift_MPa() const { return priors_.learnsSigma0() ? belief_.x(kLnAc) : 0.0; }
    double sigma0ShiftSd_MPa() const { return priors_.learnsSigma0() ? std::sqrt(belief_.P(kLnAc, kLnAc)) : 0.0; }
    std::vector<std::string> parameterNames() const override {
        return {"h_scale", "cv_scale", "dTtr_C", "Rs_ohm", "Ks_scale"};
    }

    // Solve the manifold for sigma at temperature T under adjust a (Newton; guess = start).
    double sigmaOnManifold(double T, const ModelAdjust& a, Transformation status, const PhaseMemory& mem,
                           double guess) const;

private:
    // Newton on the manifold from guess; f receives the fractions at the returned sigma.
    double solveManifold(double T, const ModelAdjust& a, Transformation status, const PhaseMemory& mem,
                         double guess, PhaseFractions& f) const;
    // w.sigma onto the manifold at w.T (from w.sigma as guess), with its fractions xi, xiS.
    void settleOnManifold(WireState& w, const ModelAdjust& a) const;
    ModelAdjust adjustOf(const kf::Vec<N>& x) const;
    // adjustOf(x), reusing aRef = adjustOf(ref) for the scales whose states x shares with ref.
    ModelAdjust adjustNear(const kf::Vec<N>& x, const kf::Vec<N>& ref, const ModelAdjust& aRef) const;
    double C_of(const ModelAdjust& a) const;
    // The displacement of stress sigma from the wire's start (sigma0, shifted under P).
    double deltaFrom0(double sigma, const ModelAdjust& a) const {
        return model_.displacementAbs(sigma, a) - model_.displacementAbs(sigma0_ + a.dSigma0_MPa, a);
    }
    // The wire a sigma point stands for, given the mean's segment as its history: its own
    // zone status (its own T, shifted temperatures and heating sign), with a fresh segment
    // anchored on the zone's start line when it has entered the zone ahead of the mean.
    // start (optional): the power parts beginStep computed at the returned state with V, and
    // whether they are exactly what the first rate evaluation there computes (a passive point:
    // propagatePoint then takes them instead of computing them again).
    struct PointStart {
        PowerParts power;
        bool exact = false;
    };
    WireState pointState(const WireState& history, double T, const ModelAdjust& a, double V,
                         PointStart* start = nullptr) const;
    // Advances the point's T over dt; returns its stress at the end. A point in a strip whose
    // net power changes sign during the interval goes passive there, as the plant's wire does
    // (6.2.1, the zone classified at every sub-step): st then leaves with the passive status and
    // the fractions it had at that instant as its memory.
    // a = adjustOf(x), passed in: the point's parameters do not change over the interval.
    // start: pointState's, for st at V0 (its power parts are used when exact).
    struct Interval;
    double propagatePoint(kf::Vec<N>& x, const ModelAdjust& a, WireState& st, const Interval& iv,
                          const PointStart& start) const;
    // A passive point (T0, S0 at the interval's start, T, S at its end) that cooled over Ms during
    // iv: integrated again, passive up to the crossing and under the forward law (a fresh segment on
    // the line) after it; st then leaves forward. false: the forward zone there is not active.
    bool enterWithinInterval(double& T, double& S, double T0, double S0, const ModelAdjust& a, WireState& st,
                             const Interval& iv) const;
    // The explicit midpoint rule over the interval (sub-steps of at most kMaxStep_s), zone status
    // frozen. k1 (optional): the power parts at (T, S, st, V0), which the first stage then takes.
    void integrate(double& T, double& S, const WireState& st, const ModelAdjust& a, const Interval& iv,
                   const PowerParts* k1 = nullptr) const;
    // The share of the interval (0..1] over which a point in a strip keeps the net power's sign
    // its zone needs (heating for reverse, cooling for forward), with V linear from V0 to V1 and
    // the point's temperature at the start; 1 for a passive point or one whose sign holds.
    double activeShare(const WireState& st, const ModelAdjust& a, double V0, double V1) const;
    // The mean wire at its new temperature T under the interval's zone: if the zone is active
    // and the net power at V (the interval's last voltage) has left its sign, the plant's wire
    // went passive inside the interval and its fractions froze; the zone's law is then not
    // allowed to run them backwards at the cooler (reverse) or warmer (forward) end.
    // V0: the interval's first voltage (only a drive moving against the zone can end it).
    WireState meanAfterInterval(double T, const ModelAdjust& a, double V0, double V) const;
    bool diverged() const { return diverged_; }
    const Estimate& markDiverged(const Sample& s);

    // The steps of step(), over the sigma points of one sample.
    static constexpr int kPoints = 2 * N + 1;
    // The points of the states that move (all but ManifoldPriors::constantStates): x and
    // x ± sqrt(c) L.col(j) for each moving j, L the Cholesky factor of P (whose columns of moving
    // states have zero rows at the constants: P has no cross terms with them). The other columns
    // repeat x with zero weight; c and W_i are the 6-state scheme's, the centre takes the rest.
    void spreadMoving(const kf::Vec<N>& x, const kf::Mat<N>& L, kf::SigmaPoints<N>& sp) const;
    // Fills sp from belief_ (Cholesky of P, repaired if need be); Diverged as generateSigmaPoints.
    kf::Health pointsOfBelief(kf::SigmaPoints<N>& sp);
    int movingPoints() const { return 2 * nMoving_ + 1; }
    // The constants' rows and columns of P (or of the smoother's link C): zero, their prior
    // variance on the diagonal.
    void holdConstants(kf::Mat<N>& P) const;
    enum class StepResult { Ok, Diverged };
    // The sigma points and what each predicts for the outputs (R, displacement, stress).
    struct PointCloud {
        kf::SigmaPoints<N> sp;
        kf::Vec<N> xMean;  // sigmaMean of sp (the prior's mean after a time update): computed once
        Eigen::Matrix<double, 1, kPoints> R_ohm, delta_mm, sigma_MPa;
        kf::Mat<N> C = kf::Mat<N>::Zero();  // Cov(posterior before, prior after): recording only
    };
    // The cloud's weighted means and (cross-)covariances: z = R, d = delta, s = sigma, x = state.
    struct CloudMoments {
        double R_ohm = 0, delta_mm = 0, sigma_MPa = 0;
        double Pzz = 0, Pdd = 0, Pdz = 0, Pss = 0, Psz = 0;
        kf::Vec<N> Pxz = kf::Vec<N>::Zero();
    };
    // The reported outputs, E[delta | R] and E[sigma | R], and their variances.
    struct OutputPosterior {
        double delta_mm = 0, var_delta = 0, sigma_MPa = 0, var_sigma = 0;
    };
    // Time update over dt: spreads the points, moves each through the heat balance (their
    // outputs at the end fill the cloud) and sets the prior with the process noise.
    StepResult propagate(const Sample& smp, double dt, PointCloud& cloud);
    // The cloud of the current belief, without a time update (first sample, repeated time).
    StepResult pointsFromBelief(const Sample& smp, PointCloud& cloud);
    // The zero-weight columns past movingPoints() repeat the centre's point and outputs.
    void fillUnused(PointCloud& cloud) const;
    CloudMoments momentsOf(const PointCloud& cloud) const;
    // Measurement update with R (skipped when R is NaN); out gets the output estimates.
    StepResult update(const Sample& smp, const CloudMoments& m, OutputPosterior& out);
    void clampParameters();
    // The posterior mean as a wire, and the bookkeeping of its last active segment.
    void followMean(const Sample& smp, const ModelAdjust& a, double V0);
    // The mean has just left the forward strip past its Mf line (before: it inside, as it was):
    // its fractions frozen where it crossed the line rather than at the sample.
    void freezeAtFinishLine(const WireState& before, const ModelAdjust& a, double V);
    // Seconds the mean has been passive at t (0 on its first passive sample; NaN: active).
    double pausedFor(double t_s) const { return t_s - pausedSince_s_; }
    const Estimate& publish(const Sample& smp, const ModelAdjust& a, const OutputPosterior& out);
    // The smoother's record of this step (recorder_ set): prior as it was, posterior as it is now.
    void record(const Sample& smp, const PointCloud& cloud, const CloudMoments& m, const kf::Gaussian<N>& prior,
                bool propagated, const OutputPosterior& out);

    SmaModel model_;
    EstimatorSettings settings_;
    ManifoldPriors priors_;
    std::array<int, N> moving_{};  // the indices of the states that move, nMoving_ of them
    int nMoving_ = N;
    kf::Vec<N> prior0_ = kf::Vec<N>::Zero();  // the prior sd of each state (reset())
    kf::Gaussian<N> belief_;  // the state x and its covariance P
    WireState meanWire_;            // the posterior mean as a wire (status, memory, fractions)
    // The mean's most recent active segment: hypotheses that lag behind the mean when it
    // leaves a zone are still inside that segment. Forgotten (Passive) once its law no longer
    // gives the mean's fractions.
    Transformation lastActiveStatus_ = Transformation::Passive;
    PhaseMemory lastActiveMem_;
    double sigma0_ = 0, xi0_ = 0, xiS0_ = 0, T0_ = 0;
    // C_of's terms that do not depend on the adjust: D(xi0) and eps_l xiS0 (set by reset()).
    double D0_ = 0, epsXiS0_ = 0;
    Estimate estimate_;       // what the last step reported
    double lastT_ = 0, lastV_ = 0;
    // The last posterior mean and its adjustOf: the next time update starts from that same mean,
    // so its scales need no new exp (adjustNear; NaN after reset: none to reuse).
    kf::Vec<N> adjustX_;
    ModelAdjust adjust_;
    bool started_ = false;
    bool diverged_ = false;
    double lastS_ = 0;
    double innovAvg_ = 0;     // exponential average of nu / sqrt(S)
    double boost_ = 0;        // 0..1: share of qTBoost in the next time update
    double varHeld_ = 0;      // var(delta) at the last step in a transformation (holdTransformationBand)
    double pausedSince_s_ = NAN;  // time of the mean's first passive sample of this passive stretch
    kf::SigmaScheme scheme_;
    // Cholesky factor of belief_.P, valid while haveFactor_ (set by the measurement update, whose
    // covariance check takes it; the next time update spreads its points from it).
    kf::Mat<N> factor_;
    bool haveFactor_ = false;
    std::vector<ManifoldStepRecord>* recorder_ = nullptr;
};

} // namespace sma::est
