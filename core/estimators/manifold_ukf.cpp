#include "estimators/manifold_ukf.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sma::est {

using kf::Mat;
using kf::Vec;

namespace {
enum Idx { iT = 0, iAh = 1, iAc = 2, iD = 3, iRs = 4, iKs = 5 };
constexpr double kMaxStep_s = 0.02;  // longest single integration step of the heat balance
constexpr int kMaxSubsteps = 100000;  // 2000 s of sub-steps: a bound for callers without TimeGapGuard
} // namespace

ManifoldUkf::ManifoldUkf(const SmaModel& model, const EstimatorSettings& settings,
                                       const ManifoldPriors& priors)
    : model_(model), settings_(settings), priors_(priors), scheme_(kf::SigmaScheme::thesis(1.0)) {
    reset();
}

void ManifoldUkf::reset() {
    ws_ = model_.initialState();
    lastActiveStatus_ = Transformation::Passive;
    sigma0_ = ws_.sigma;
    xi0_ = ws_.xi;
    xiS0_ = ws_.xiS;
    T0_ = ws_.T;
    g_.x.setZero();
    g_.x(iT) = ws_.T;
    g_.x(iAh) = priors_.lnAh_mean;
    g_.x(iKs) = priors_.lnKs_mean;
    Vec<N> sd;
    sd << priors_.T_sd_C, priors_.lnAh_sd, priors_.lnAc_sd, priors_.dTtr_sd_C, priors_.Rs_sd_ohm,
        std::max(priors_.lnKs_sd, 1e-6);
    g_.P = sd.cwiseProduct(sd).asDiagonal();
    e_ = Estimate{};
    e_.nParams = 5;
    diag_.clear();
    started_ = false;
    diverged_ = false;
    haveFactor_ = false;
    innovAvg_ = 0;
    boost_ = 0;
}

const Estimate& ManifoldUkf::markDiverged(const Sample& s) {
    // A diverged filter says so and holds its last good state until reset(); it never
    // emits garbage.
    diverged_ = true;
    e_.t_s = s.t_s;
    e_.diverged = true;
    e_.health = kf::Health::Diverged;
    return e_;
}

ModelAdjust ManifoldUkf::adjustOf(const Vec<N>& x) const {
    ModelAdjust a;
    a.hScale = std::exp(x(iAh));
    a.cvScale = std::exp(x(iAc));
    a.dTtr_C = x(iD);
    a.Rseries_ohm = x(iRs);
    a.stiffScale = std::exp(x(iKs));
    return a;
}

ModelAdjust ManifoldUkf::adjustNear(const Vec<N>& x, const Vec<N>& ref, const ModelAdjust& aRef) const {
    // A sigma point x +- col_i of the lower Cholesky factor leaves the states above row i
    // exactly at the mean's values; their scales need no new exp.
    ModelAdjust a = aRef;
    if (x(iAh) != ref(iAh)) a.hScale = std::exp(x(iAh));
    if (x(iAc) != ref(iAc)) a.cvScale = std::exp(x(iAc));
    a.dTtr_C = x(iD);
    a.Rseries_ohm = x(iRs);
    if (x(iKs) != ref(iKs)) a.stiffScale = std::exp(x(iKs));
    return a;
}

double ManifoldUkf::C_of(const ModelAdjust& a) const {
    // The known initial state fixes C for every stiffness hypothesis (B.1 integrated).
    const auto& m = model_.material();
    const double D0 = m.Dm * xi0_ + m.Da * (1.0 - xi0_);
    return sigma0_ - D0 * (model_.strain(sigma0_, a) - m.eps_l * xiS0_);
}

double ManifoldUkf::sigmaOnManifold(double T, const ModelAdjust& a, Transformation status,
                                           const PhaseMemory& mem, double guess) const {
    PhaseFractions f;
    return solveManifold(T, a, status, mem, guess, f);
}

double ManifoldUkf::solveManifold(double T, const ModelAdjust& a, Transformation status, const PhaseMemory& mem,
                                  double guess, PhaseFractions& f) const {
    const auto& m = model_.material();
    const double C = C_of(a);
    // The constitutive law g(sigma) = 0 and its slope dg/dsigma = Xa - D A1 > 0 (the
    // denominator of F5, B.13/B.20), at s with the fractions f there.
    const auto law = [&](double s, double& dg) {
        double A1;
        const double eps = model_.strainWithSlope(s, a, A1);
        const double D = m.Dm * f.xi + m.Da * (1.0 - f.xi);
        dg = 1.0 - (m.Dm - m.Da) * f.psi1 * (eps - m.eps_l * f.xiS) - D * (A1 - m.eps_l * f.psi3);
        if (!(dg > 1e-6)) dg = 1e-6;
        return s - D * (eps - m.eps_l * f.xiS) - m.Theta * (T - T0_) - C;
    };
    if (status == Transformation::Passive) {
        // Outside the strips the fractions are the segment's constants (f holds at any sigma)
        // and g is smooth and rising (g' = 1 - D A1 >= 1 with the bias' A1 < 0): plain Newton
        // without the bracket below, the fractions taken once. g'' = -D eps''(sigma), so with a
        // linear bias g is affine and one step lands on the root (the confirming evaluation
        // would find a step of ~1e-13 MPa). With a curved bias (the beam) a step lands within
        // |g''| step^2 / (2 min g') of the root (Taylor with the remainder; min g' over the step
        // and a little beyond it >= dg - |g''| (|step| + 1e-3)), and is accepted without the
        // confirming evaluation when that bound is below 1e-6 MPa - ten times finer than the
        // 1e-5 MPa the general loop's own test returns. A far guess (a step over 50 MPa) or a
        // slow convergence goes to the general loop, from the guess.
        f = model_.fractions(T, guess, status, mem, a);
        const double D = m.Dm * f.xi + m.Da * (1.0 - f.xi);
        double s = guess;
        for (int it = 0; it < 8; ++it) {
            double dg;
            const double step = law(s, dg) / dg;
            if (std::abs(step) < 1e-5) return s;
            if (!(std::abs(step) <= 50.0)) break;
            if (model_.biasIsLinear()) return s - step;
            const double lo = std::min(s, s - step) - 1e-3, hi = std::max(s, s - step) + 1e-3;
            const double M = D * model_.strainCurvatureBound(lo, hi, a);  // >= |g''| there
            const double gMin = dg - M * (std::abs(step) + 1e-3);
            s -= step;
            if (gMin > 0.5 * dg && 0.5 * M * step * step <= 1e-6 * gMin) return s;
        }
    }
    double s = guess;
    // g mostly rises with sigma (dg below), so a root lies between the points where g was seen
    // negative (lo) and positive (hi). Where the fractions saturate (xiS reaching 1 in the
    // forward strip) g has kinks across which plain Newton can cycle for good - seen: two
    // points 75 MPa apart, 500 MPa off the manifold, returned after the last iteration as
    // the wire's stress (a 1.4 mm jump of the displacement). A Newton step that leaves the
    // bracket is replaced by bisection, which always converges to a root inside it (g need
    // not be monotone there: the law can have more than one root, and starting from the
    // previous stress keeps the one the wire is on).
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    for (int it = 0; it < 60; ++it) {
        f = model_.fractions(T, s, status, mem, a);
        double dg;
        const double g = law(s, dg);
        const double step = g / dg;
        // Converged: s is within 1e-5 MPa of the root (quadratic convergence), and f is
        // exactly its fractions, so the caller needs no second evaluation.
        if (std::abs(step) < 1e-5) return s;
        (g > 0 ? hi : lo) = s;
        double next = s - std::clamp(step, -50.0, 50.0);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // both ends are known here
        if (hi - lo < 1e-5) return s;  // s is an end of the bracket, and f is its fractions
        s = next;
    }
    f = model_.fractions(T, s, status, mem, a);
    return s;
}

void ManifoldUkf::settleOnManifold(WireState& w, const ModelAdjust& a) const {
    PhaseFractions f;
    w.sigma = solveManifold(w.T, a, w.status, w.mem, w.sigma, f);
    w.xi = f.xi;
    w.xiS = f.xiS;
}

WireState ManifoldUkf::pointState(const WireState& hist, double T, const ModelAdjust& a, double V) const {
    if (hist.status == Transformation::Passive && lastActiveStatus_ != Transformation::Passive) {
        // The mean has left its last segment. A hypothesis still inside that strip and still
        // moving its way (heating for reverse, cooling for forward) has not left it.
        const PhaseDiagram& d = model_.diagram();
        const double Tm = T - a.dTtr_C;
        const bool inStrip = lastActiveStatus_ == Transformation::Reverse ? d.inReverseStrip(Tm, hist.sigma)
                                                                          : d.inForwardStrip(Tm, hist.sigma);
        if (inStrip) {
            WireState c = hist;
            c.T = T;
            c.status = lastActiveStatus_;
            c.mem = lastActiveMem_;
            settleOnManifold(c, a);
            const double Rw = model_.wireResistance(T, c.sigma, c.xi, c.status, c.mem, a);
            const double P = model_.netPower(T, Rw, V, a);
            if (d.classify(T - a.dTtr_C, c.sigma, P) == lastActiveStatus_) return c;
        }
    }
    WireState s = hist;
    s.T = T;
    settleOnManifold(s, a);
    const Transformation before = s.status;
    model_.beginStep(s, V, a);
    if (before == Transformation::Passive && s.status != Transformation::Passive) {
        // Entered the strip from outside while the mean was still outside: this hypothesis
        // crossed the start line (As or Ms, in the material's frame) during the interval, so
        // its segment began there, not at its current point. (A point that was already
        // inside the strip - a pause or a reversal - starts a fresh segment where it is.)
        const auto& m = model_.material();
        PhaseMemory& j = s.mem;
        const PhaseMemory& h = hist.mem;
        bool clamped = false;
        if (s.status == Transformation::Reverse) {
            if (h.T_j - h.sigma_j / m.CA < m.As) {
                const double theta = j.T_j - j.sigma_j / m.CA;
                if (theta > m.As) {
                    j.T_j -= theta - m.As;
                    clamped = true;
                }
            }
        } else if (h.T_j - h.sigma_j / m.CM > m.Ms) {
            const double theta = j.T_j - j.sigma_j / m.CM;
            if (theta < m.Ms) {
                j.T_j += m.Ms - theta;
                clamped = true;
            }
        }
        if (clamped) {
            settleOnManifold(s, a);
        }
    }
    return s;
}

double ManifoldUkf::propagatePoint(Vec<N>& x, const ModelAdjust& a, const WireState& st, double dt, double V0,
                                   double V1) const {
    // Bounded and checked before the conversion (a time gap; TimeGapGuard keeps dt <= 10 s, so
    // the cap only matters to a caller without it: the sub-steps then get longer).
    const double nd = std::ceil(dt / kMaxStep_s - 1e-9);
    const int n = nd >= 1.0 && nd <= kMaxSubsteps ? static_cast<int>(nd) : nd > kMaxSubsteps ? kMaxSubsteps : 1;
    const double h = dt / n;
    double T = x(iT), S = st.sigma;
    for (int i = 0; i < n; ++i) {
        const double va = V0 + (V1 - V0) * (double(i) / n), vb = V0 + (V1 - V0) * (double(i + 1) / n);
        const double vm = 0.5 * (va + vb);
        // Explicit midpoint rule (2nd order): over <= 20 ms the heat balance moves T by at
        // most ~1 °C, and the midpoint rule's error is far below the filter's own drift
        // (q_T) - against RK4 the figures move by at most 0.0005 mm RMSE (square-10s) while
        // the step costs about a fifth less (two model evaluations per point instead of four).
        const ModelRates k1 = model_.rates(T, S, st.status, st.mem, va, a);
        const ModelRates k2 = model_.rates(T + 0.5 * h * k1.dT, S + 0.5 * h * k1.dsigma, st.status, st.mem, vm, a);
        T += h * k2.dT;
        S += h * k2.dsigma;
    }
    x(iT) = T;
    return S;
}

const Estimate& ManifoldUkf::step(const Sample& smp) {
    if (diverged_) return markDiverged(smp);
    kf::SigmaPoints<N> sp;
    constexpr int P = 2 * N + 1;
    Eigen::Matrix<double, 1, P> Rz, Dz, Sz;
    bool propagated = false;
    if (started_) {
        const double dt = smp.t_s - lastT_;
        if (dt > 0) {
            // Zone status and segment memory for this interval, judged at the posterior mean.
            const ModelAdjust aMean = adjustOf(g_.x);
            model_.beginStep(ws_, lastV_, aMean);
            if (haveFactor_) {
                // P is the last update's, whose Cholesky factor that update already took.
                kf::spreadSigmaPoints<N>(g_.x, factor_, kf::sigmaWeights(scheme_, N), sp);
            } else if (kf::generateSigmaPoints<N>(g_, scheme_, sp, &diag_) == kf::Health::Diverged) {
                return markDiverged(smp);
            }
            haveFactor_ = false;
            for (int i = 0; i < sp.count; ++i) {
                Vec<N> xi = sp.X.col(i);
                const ModelAdjust a = adjustNear(xi, g_.x, aMean);
                const WireState st = pointState(ws_, xi(iT), a, lastV_);
                const double sEnd = propagatePoint(xi, a, st, dt, lastV_, smp.V_sma_V);
                sp.X.col(i) = xi;
                // The propagated points also serve the measurement update: the process noise
                // added below is orders of magnitude below their spread, so regenerating them
                // from the prior (twice the cost) changes nothing measurable.
                const PhaseFractions f = model_.fractions(xi(iT), sEnd, st.status, st.mem, a);
                Rz(i) = model_.wireResistance(xi(iT), sEnd, f.xi, st.status, st.mem, a) + model_.seriesResistance(a);
                Dz(i) = model_.displacementAbs(sEnd, a) - model_.displacementAbs(sigma0_, a);
                Sz(i) = sEnd;
            }
            g_.x = kf::sigmaMean<N, P>(sp.X, sp.wm);
            g_.P = kf::sigmaCovariance<N, P>(sp.X, sp.wc, g_.x);
            Vec<N> q;
            q << priors_.qT + boost_ * priors_.qTBoost, priors_.qLnAh, priors_.qLnAc, priors_.qdTtr, priors_.qRs, priors_.qLnKs;
            g_.P.diagonal() += q * dt;
            // With the thesis scheme every weight is positive, so this is a sum of outer
            // products plus a non-negative diagonal: positive semi-definite by construction.
            // The update below works from it and repairs its own result; next step's points
            // are spread from that (one Cholesky factor per step instead of three).
            if (!g_.P.allFinite()) return markDiverged(smp);
            kf::symmetrize<N>(g_.P);
            propagated = true;
        }
    }
    started_ = true;
    lastT_ = smp.t_s;
    lastV_ = smp.V_sma_V;

    if (!propagated) {
        // First sample (or a repeated time stamp): points from the current belief.
        if (kf::generateSigmaPoints<N>(g_, scheme_, sp, &diag_) == kf::Health::Diverged) return markDiverged(smp);
        for (int i = 0; i < P; ++i) {
            const Vec<N> xi = sp.X.col(i);
            const ModelAdjust a = adjustOf(xi);
            const WireState st = pointState(ws_, xi(iT), a, smp.V_sma_V);
            Rz(i) = model_.wireResistance(st.T, st.sigma, st.xi, st.status, st.mem, a) + model_.seriesResistance(a);
            Dz(i) = model_.displacementAbs(st.sigma, a) - model_.displacementAbs(sigma0_, a);
            Sz(i) = st.sigma;
        }
    }
    const double zPred = (Rz.array() * sp.wm.transpose().array()).sum();
    const double dMean = (Dz.array() * sp.wm.transpose().array()).sum();
    const double sMean = (Sz.array() * sp.wm.transpose().array()).sum();
    const Vec<N> xMean = kf::sigmaMean<N, P>(sp.X, sp.wm);
    double Pzz = 0, Pdd = 0, Pdz = 0, Pss = 0, Psz = 0;
    Vec<N> Pxz = Vec<N>::Zero();
    for (int i = 0; i < P; ++i) {
        const double dz = Rz(i) - zPred, dd = Dz(i) - dMean, ds = Sz(i) - sMean;
        Pzz += sp.wc(i) * dz * dz;
        Pdd += sp.wc(i) * dd * dd;
        Pdz += sp.wc(i) * dd * dz;
        Pss += sp.wc(i) * ds * ds;
        Psz += sp.wc(i) * ds * dz;
        Pxz += sp.wc(i) * (sp.X.col(i) - xMean) * dz;
    }
    e_.R_pred_ohm = zPred;
    double varDelta = Pdd, varSigma = Pss;
    double deltaPost = dMean, sigmaPost = sMean;
    if (std::isfinite(smp.R_meas_ohm)) {
        const double S = Pzz + measurementVariance(smp, settings_);
        lastS_ = S;
        const double innov = smp.R_meas_ohm - zPred;
        if (priors_.qTBoost > 0) {
            innovAvg_ += priors_.boostRate * (innov / std::sqrt(S) - innovAvg_);
            boost_ = std::clamp((std::abs(innovAvg_) - priors_.boostThreshold) / priors_.boostThreshold, 0.0, 1.0);
        }
        Vec<N> K = Pxz / S;
        if (ws_.status == Transformation::Passive && priors_.freezeInPassive) {
            // Outside the transformation strips the resistance carries next to no information
            // on h, Cv, the temperature shift or the stiffness (dR/dlnKs ~ 0.03 ohm there), so
            // any gain on them would only feed sigma-point artefacts and noise into the
            // parameters. They are treated as "consider" states (Schmidt-Kalman) there: no
            // update, but their uncertainty still shapes T's and R_s's.
            K(iAh) = K(iAc) = K(iD) = K(iKs) = 0.0;
        }
        const kf::Gaussian<N> backup = g_;
        g_.x += K * innov;
        // P+ = P - K Pxz^T - Pxz K^T + K S K^T: valid for any gain (equals P - Pxz Pxz^T / S
        // for the optimal one).
        g_.P += -K * Pxz.transpose() - Pxz * K.transpose() + S * K * K.transpose();
        const kf::Health h = kf::ensurePositiveDefinite<N>(g_.P, 1e-12, nullptr, &factor_);
        if (h == kf::Health::Diverged || !g_.x.allFinite()) {
            g_ = backup;
            diag_.report(kf::Health::Diverged, "manifold-ukf update", "non-finite posterior; step undone");
            return markDiverged(smp);
        }
        haveFactor_ = true;
        if (h == kf::Health::Recovered) diag_.report(h, "manifold-ukf update", "P repaired");
        e_.health = h;
        e_.innov_ohm = innov;
        e_.nis = innov * innov / S;
        varDelta = std::max(0.0, Pdd - Pdz * Pdz / S);
        deltaPost = dMean + Pdz / S * innov;
        sigmaPost = sMean + Psz / S * innov;
        varSigma = std::max(0.0, Pss - Psz * Psz / S);
    } else {
        e_.innov_ohm = 0;
        e_.nis = 0;
        e_.health = kf::Health::Skipped;
    }
    // Keep the parameters physical (a wild innovation must not flip a scale's sign).
    g_.x(iAh) = std::clamp(g_.x(iAh), std::log(0.3), std::log(3.0));
    g_.x(iAc) = std::clamp(g_.x(iAc), std::log(0.5), std::log(2.0));
    g_.x(iD) = std::clamp(g_.x(iD), -25.0, 25.0);
    g_.x(iRs) = std::clamp(g_.x(iRs), -3.0, 3.0);
    g_.x(iKs) = std::clamp(g_.x(iKs), std::log(0.5), std::log(2.0));

    // The posterior mean as a wire: sigma on the manifold, fractions by the closed forms.
    const ModelAdjust a = adjustOf(g_.x);
    ws_ = pointState(ws_, g_.x(iT), a, smp.V_sma_V);
    if (ws_.status != Transformation::Passive) {
        lastActiveStatus_ = ws_.status;
        lastActiveMem_ = ws_.mem;
    } else if (lastActiveStatus_ != Transformation::Passive) {
        // The last segment describes the mean's history only while its law still gives the
        // mean's own fractions. Once the mean has gone back through the strip (a pause, then
        // heating after a forward segment), the segment is over for every hypothesis: in
        // the plant any passive step starts a fresh one. Kept longer, it was picked up again
        // cycles later - seen: a fully martensitic wire whose heating peaked inside the
        // forward strip took the previous cycle's segment there, its xiS went to where that
        // segment's law puts the point, and the displacement jumped 0.02 mm in one sample
        // (thesis-decaying at 55.4 s, test AHeatingPeakInsideTheForwardStripStartsAFreshSegment).
        // A threshold of 1e-3 to 3e-2 gives the same figures on the cases (on the
        // decaying sine the gap grows to 0.06-1 in each passive stretch); 1e-3 costs one
        // rig-like run 4 %.
        constexpr double kSegmentGap = 1e-2;
        const PhaseFractions f = model_.fractions(ws_.T, ws_.sigma, lastActiveStatus_, lastActiveMem_, a);
        if (std::max(std::abs(f.xi - ws_.xi), std::abs(f.xiS - ws_.xiS)) > kSegmentGap)
            lastActiveStatus_ = Transformation::Passive;
    }

    e_.t_s = smp.t_s;
    e_.T_C = ws_.T;
    e_.sigma_MPa = ws_.sigma;
    e_.xi = ws_.xi;
    e_.xiS = ws_.xiS;
    e_.delta_mm = model_.displacementAbs(ws_.sigma, a) - model_.displacementAbs(sigma0_, a);
    if (priors_.outputFromPoints) {
        e_.delta_mm = deltaPost;
        e_.sigma_MPa = sigmaPost;
    }
    e_.delta_sd_mm = std::sqrt(varDelta + priors_.deltaFloor_mm * priors_.deltaFloor_mm);
    e_.P_T = g_.P(iT, iT);
    e_.P_sigma = varSigma;
    e_.zone = static_cast<int>(ws_.status);
    e_.params = {a.hScale, a.cvScale, a.dTtr_C, a.Rseries_ohm, a.stiffScale, 0.0};
    // Scales are learned as logarithms: sd(a) ~ a sd(ln a) (first order).
    const auto sd = [this](int i) { return std::sqrt(std::max(0.0, g_.P(i, i))); };
    e_.paramsSd = {a.hScale * sd(iAh), a.cvScale * sd(iAc), sd(iD), sd(iRs), a.stiffScale * sd(iKs),
                   std::numeric_limits<double>::quiet_NaN()};
    e_.diverged = false;
    return e_;
}

} // namespace sma::est
