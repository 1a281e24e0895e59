#include "estimators/manifold_ukf.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sma::est {

using kf::Mat;
using kf::Vec;

namespace {
// A passive wire w stands inside the strip of its last active segment (status): it paused there
// (the net power left the zone's sign) rather than having left the strip.
bool pausedInsideStrip(const SmaModel& model, const WireState& w, Transformation status, const ModelAdjust& a) {
    const PhaseDiagram& d = model.diagram();
    const double Tm = w.T - a.dTtr_C;
    return status == Transformation::Reverse ? d.inReverseStrip(Tm, w.sigma) : d.inForwardStrip(Tm, w.sigma);
}
// How long the mean must stand passive inside its last strip before that segment is over
// (followMean): 40 ms, one DAQ block of 5 samples at 100 Hz from the first passive sample to the
// fifth; shorter passive runs at a steady drive are the filter's own noise (docs/decisions.md, 49).
constexpr double kPause_s = 0.04 - 1e-9;
// Short names of ManifoldUkf::StateIndex for the algebra below.
constexpr int iT = ManifoldUkf::kT, iAh = ManifoldUkf::kLnAh, iAc = ManifoldUkf::kLnAc, iD = ManifoldUkf::kDTtr,
              iRs = ManifoldUkf::kRs, iKs = ManifoldUkf::kLnKs;
constexpr double kMaxStep_s = 0.02;  // longest single integration step of the heat balance
constexpr int kMaxSubsteps = 100000;  // 2000 s of sub-steps: a bound for callers without TimeGapGuard
// The forward strip's start line Ms (the wire at T, S in the material's frame), as
// f = sigma - (T - Ms) CM: negative on the hot side.
inline double msLine(const SmaMaterial& m, const ModelAdjust& a, double T, double S) { return S - (T - a.dTtr_C - m.Ms) * m.CM; }
// A passive point cooled from (T0, S0) to (T, S) over Ms into the forward strip (a few operations,
// inline: every passive point of every step asks). Heating over As is not resolved: decision 77
// measured it and did not make it (it cost a pinned clause on the first onset of learned wires).
inline bool coolsOverMs(const SmaMaterial& m, const ModelAdjust& a, double T0, double S0, double T, double S) {
    return T < T0 && msLine(m, a, T0, S0) < 0 && msLine(m, a, T, S) >= 0;
}
} // namespace

// An interval of the heat balance: dt from V0 to V1 (linear), in n sub-steps of h. Set up once per
// time update for all the sigma points (the same dt and voltages), not once per point.
struct ManifoldUkf::Interval {
    double dt = 0, V0 = 0, V1 = 0, h = 0;
    int n = 1;
    Interval(double dt_s, double V0_V, double V1_V) : dt(dt_s), V0(V0_V), V1(V1_V) {
        // Bounded and checked before the conversion (a time gap; TimeGapGuard keeps dt <= 10 s, so
        // the cap only matters to a caller without it: the sub-steps then get longer).
        const double nd = std::ceil(dt / kMaxStep_s - 1e-9);
        n = nd >= 1.0 && nd <= kMaxSubsteps ? static_cast<int>(nd) : nd > kMaxSubsteps ? kMaxSubsteps : 1;
        h = dt / n;
        vRms1 = n == 1 ? rmsOfRamp(V0, V1) : 0.0;
    }
    // The rms voltage of a linear ramp from va to vb (the sign of its mean): integrate()'s second
    // stage. Once per interval for the usual single sub-step, shared by every sigma point.
    static double rmsOfRamp(double va, double vb) {
        return va == vb ? va : std::copysign(std::sqrt((va * va + va * vb + vb * vb) / 3.0), va + vb);
    }
    double vRms1 = 0;
};

ManifoldUkf::ManifoldUkf(const SmaModel& model, const EstimatorSettings& settings,
                                       const ManifoldPriors& priors)
    : model_(model), settings_(settings), priors_(priors), scheme_(kf::SigmaScheme::thesis(1.0)) {
    nMoving_ = 0;
    for (int i = 0; i < N; ++i)
        if (i == iT || !(priors_.constantStates & (1u << i))) moving_[static_cast<std::size_t>(nMoving_++)] = i;
    reset();
}

void ManifoldUkf::spreadMoving(const Vec<N>& x, const Mat<N>& L, kf::SigmaPoints<N>& sp) const {
    const kf::SigmaWeights w = kf::sigmaWeights(scheme_, N);
    if (nMoving_ == N) {
        kf::spreadSigmaPoints<N>(x, L, w, sp);
        return;
    }
    const double c = std::sqrt(w.spread);
    sp.X.colwise() = x;
    sp.wm.setZero();
    sp.wc.setZero();
    for (int k = 0; k < nMoving_; ++k) {
        const int j = moving_[static_cast<std::size_t>(k)];
        sp.X.col(1 + k) = x + c * L.col(j);
        sp.X.col(1 + nMoving_ + k) = x - c * L.col(j);
        sp.wm(1 + k) = sp.wm(1 + nMoving_ + k) = w.wi;
    }
    // The constants' points sit on the centre: their weight is the centre's.
    sp.wm(0) = 1.0 - 2.0 * nMoving_ * w.wi;
    sp.wc = sp.wm;
    sp.wc(0) += w.wc0 - w.wm0;
    // A constant never moves: its rows of the moving columns are zero (P has no cross terms with
    // it), so the points differ from x only in the moving states.
    for (int i = 0; i < N; ++i)
        if (i != iT && (priors_.constantStates & (1u << i))) sp.X.row(i).setConstant(x(i));
}

kf::Health ManifoldUkf::pointsOfBelief(kf::SigmaPoints<N>& sp) {
    if (nMoving_ == N) return kf::generateSigmaPoints<N>(belief_, scheme_, sp, &diag_);
    if (!belief_.x.allFinite() || !belief_.P.allFinite()) {
        diag_.report(kf::Health::Diverged, "manifold-ukf", "non-finite belief");
        return kf::Health::Diverged;
    }
    Mat<N> P = belief_.P, L;
    const kf::Health h = kf::ensurePositiveDefinite<N>(P, 1e-12, nullptr, &L);
    if (h == kf::Health::Diverged) return h;
    spreadMoving(belief_.x, L, sp);
    return h;
}

void ManifoldUkf::holdConstants(kf::Mat<N>& P) const {
    if (nMoving_ == N) return;
    for (int i = 0; i < N; ++i) {
        if (i == iT || !(priors_.constantStates & (1u << i))) continue;
        P.row(i).setZero();
        P.col(i).setZero();
        P(i, i) = prior0_(i) * prior0_(i);
    }
}

void ManifoldUkf::reset() {
    meanWire_ = model_.initialState();
    lastActiveStatus_ = Transformation::Passive;
    sigma0_ = meanWire_.sigma;
    xi0_ = meanWire_.xi;
    xiS0_ = meanWire_.xiS;
    T0_ = meanWire_.T;
    const auto& mat = model_.material();
    D0_ = mat.Dm * xi0_ + mat.Da * (1.0 - xi0_);
    epsXiS0_ = mat.eps_l * xiS0_;
    belief_.x.setZero();
    belief_.x(iT) = meanWire_.T;
    belief_.x(iAh) = priors_.lnAh_mean;
    belief_.x(iKs) = priors_.lnKs_mean;
    if (!priors_.learnsSigma0()) belief_.x(iAc) = priors_.lnAc_mean;
    belief_.x(iD) = priors_.dTtr_mean_C;
    Vec<N> sd;
    sd << priors_.T_sd_C, priors_.lnAh_sd, priors_.learnsSigma0() ? priors_.sigma0Shift_sd_MPa : priors_.lnAc_sd,
        priors_.dTtr_sd_C, priors_.Rs_sd_ohm,
        std::max(priors_.lnKs_sd, 1e-6);
    belief_.P = sd.cwiseProduct(sd).asDiagonal();
    prior0_ = sd;
    adjustX_.setConstant(std::numeric_limits<double>::quiet_NaN());
    estimate_ = Estimate{};
    estimate_.nParams = 5;
    diag_.clear();
    started_ = false;
    diverged_ = false;
    haveFactor_ = false;
    innovAvg_ = 0;
    boost_ = 0;
    varHeld_ = 0;
    pausedSince_s_ = NAN;
}

const Estimate& ManifoldUkf::markDiverged(const Sample& s) {
    // A diverged filter says so and holds its last good state until reset(); it never
    // emits garbage.
    diverged_ = true;
    estimate_.t_s = s.t_s;
    estimate_.diverged = true;
    estimate_.health = kf::Health::Diverged;
    return estimate_;
}

ModelAdjust ManifoldUkf::adjustOf(const Vec<N>& x) const {
    ModelAdjust a;
    a.hScale = std::exp(x(iAh));
    if (priors_.learnsSigma0()) a.dSigma0_MPa = x(iAc);
    else a.cvScale = std::exp(x(iAc));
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
    if (priors_.learnsSigma0()) a.dSigma0_MPa = x(iAc);
    else if (x(iAc) != ref(iAc)) a.cvScale = std::exp(x(iAc));
    a.dTtr_C = x(iD);
    a.Rseries_ohm = x(iRs);
    if (x(iKs) != ref(iKs)) a.stiffScale = std::exp(x(iKs));
    return a;
}

double ManifoldUkf::C_of(const ModelAdjust& a) const {
    // The known initial state fixes C for every stiffness hypothesis (B.1 integrated); only the
    // strain at sigma0 depends on the adjust (D0_, epsXiS0_: reset()). Under P the wire started
    // at sigma0 + shift with the same fractions.
    const double s0 = sigma0_ + a.dSigma0_MPa;
    return s0 - D0_ * (model_.strain(s0, a) - epsXiS0_);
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

WireState ManifoldUkf::pointState(const WireState& hist, double T, const ModelAdjust& a, double V,
                                  PointStart* start) const {
    if (start) start->exact = false;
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
    const bool exact = model_.beginStep(s, V, a, start ? &start->power : nullptr);
    if (start) start->exact = exact;  // passive: the branch below does not apply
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

// Inlined into propagatePoint (its only caller): as a call, with its seven arguments (then), it cost
// 2 % of a step (callgrind, BM_SelfsenseFull/spring).
[[gnu::always_inline]] inline void ManifoldUkf::integrate(double& T, double& S, const WireState& st, const ModelAdjust& a,
                                                          const Interval& iv, const PowerParts* k1Power) const {
    const int n = iv.n;
    const double h = iv.h, V0 = iv.V0, V1 = iv.V1;
    // Each sub-step's first voltage is the last one's end voltage (the same expression).
    double va = V0 + (V1 - V0) * (0.0 / n);
    for (int i = 0; i < n; ++i) {
        const double vb = V0 + (V1 - V0) * (double(i + 1) / n);
        // The second stage's voltage is the ramp's rms, not its midpoint: the Joule power goes as
        // V^2, whose mean over a linear ramp is (va^2 + va vb + vb^2) / 3, (vb - va)^2 / 12 above
        // the midpoint's square. At a square wave's switch (0 <-> 6.2 V within one 10 ms sample)
        // the midpoint put a quarter less energy into that interval than the plant, 0.1 degC at
        // every switch on and off; noise-free square-10s, the set's wire: N learned Ks x 0.9961
        // and R_s +0.0009 ohm to explain it (docs/decisions.md, entry 77).
        const double vm = n == 1 ? iv.vRms1 : Interval::rmsOfRamp(va, vb);
        // Explicit midpoint rule (2nd order): over <= 20 ms the heat balance moves T by at
        // most ~1 °C, and the midpoint rule's error is far below the filter's own drift
        // (q_T) - against RK4 the figures move by at most 0.0005 mm RMSE (square-10s) while
        // the step costs about a fifth less (two model evaluations per point instead of four).
        // va is V0 exactly at i = 0 (V0 + (V1 - V0) * 0), where k1Power belongs.
        const ModelRates k1 = model_.rates(T, S, st.status, st.mem, va, a, i == 0 ? k1Power : nullptr);
        const ModelRates k2 = model_.rates(T + 0.5 * h * k1.dT, S + 0.5 * h * k1.dsigma, st.status, st.mem, vm, a);
        T += h * k2.dT;
        S += h * k2.dsigma;
        va = vb;
    }
}

double ManifoldUkf::activeShare(const WireState& st, const ModelAdjust& a, double V0, double V1) const {
    if (st.status == Transformation::Passive || V0 == V1) return 1.0;
    // Only a falling drive ends heating and only a rising one ends cooling (at the start
    // temperature; over one interval T moves the loss by far less than a switch moves V^2).
    const bool reverse = st.status == Transformation::Reverse;
    if (reverse != (std::abs(V1) < std::abs(V0))) return 1.0;
    const double Rw = model_.wireResistance(st.T, st.sigma, st.xi, st.status, st.mem, a);
    const auto keeps = [&](double V) {
        const double P = model_.netPower(st.T, Rw, V, a);
        return reverse ? P > 0 : P < 0;
    };
    if (keeps(V1)) return 1.0;
    // The plant classifies the zone at the start of every 1 ms sub-step (PlantSimulator): the
    // wire goes passive at the first instant its net power has the other sign. Bisection to
    // 1/256 of the interval (40 µs at 100 Hz, below the plant's own sub-step).
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 8; ++it) {
        const double mid = 0.5 * (lo + hi);
        (keeps(V0 + (V1 - V0) * mid) ? lo : hi) = mid;
    }
    return hi;
}

bool ManifoldUkf::enterWithinInterval(double& T, double& S, double T0, double S0, const ModelAdjust& a, WireState& st,
                                      const Interval& iv) const {
    // A passive point whose end of the interval lies in the forward strip crossed its start line Ms
    // from the hot side during the interval (coolsOverMs). The plant classifies its zone at every 1 ms sub-step, so its wire transforms, and releases or
    // takes the latent heat, from the crossing on; integrated passive to the end, the point missed
    // that heat and its fractions jumped to the law's at the next sample (pointState anchors the
    // segment on the line): noise-free square-10s, the set's wire, N's forward transformation ran
    // 0.002 in xi ahead of the plant, 0.007 mm and -0.004 ohm, and N took it for a stiffness
    // (docs/decisions.md, entry 77). The crossing by linear interpolation of the line's function
    // (over <= 20 ms a passive point's T and sigma move nearly linearly), then the law from there.
    // The caller asked coolsOverMs first (a point already inside the strip, a pause, crossed none);
    // here whether the zone there is active (the net power's sign at the interval's end).
    const PhaseDiagram& d = model_.diagram();
    const auto& m = model_.material();
    const double Rw = model_.wireResistance(T, S, st.xi, st.status, st.mem, a);
    const Transformation z = d.classify(T - a.dTtr_C, S, model_.netPower(T, Rw, iv.V1, a));
    if (z != Transformation::Forward) return false;
    const double f0 = msLine(m, a, T0, S0), f1 = msLine(m, a, T, S);
    const double share = std::clamp(f0 / (f0 - f1), 0.0, 1.0);
    const double Vs = iv.V0 + (iv.V1 - iv.V0) * share;
    T = T0;
    S = S0;
    integrate(T, S, st, a, Interval(share * iv.dt, iv.V0, Vs));
    // A fresh segment on the line: the passive fractions and resistivity as its base point.
    st.mem = PhaseMemory{S, T - a.dTtr_C, st.xi, st.xiS, st.mem.rho_j};
    st.status = z;
    st.T = T;
    st.sigma = S;
    integrate(T, S, st, a, Interval((1.0 - share) * iv.dt, Vs, iv.V1));
    return true;
}

double ManifoldUkf::propagatePoint(Vec<N>& x, const ModelAdjust& a, WireState& st, const Interval& iv,
                                   const PointStart& start) const {
    const double dt = iv.dt, V0 = iv.V0, V1 = iv.V1;
    double T = x(iT), S = st.sigma;
    // Most points are passive or see a steady drive: they skip the call.
    const double share = st.status == Transformation::Passive || V0 == V1 ? 1.0 : activeShare(st, a, V0, V1);
    if (share >= 1.0) {
        // A passive point's first stage repeats beginStep's power at the same point and V0.
        const double T0 = T, S0 = S;
        integrate(T, S, st, a, iv, start.exact ? &start.power : nullptr);
        // Cooling over Ms only: over As (heating) the same resolution cost the first onset of learned
        // wires (constant chain, Cv x 0.9 thesis-decaying seed 7: 0.00589 -> 0.00600 mm, past its
        // pinned third of the best thesis variant, 0.00592), for 0.0008 -> 0.0005 mm on the
        // noise-free square wave (docs/decisions.md, entry 77).
        if (st.status == Transformation::Passive && coolsOverMs(model_.material(), a, T0, S0, T, S))
            enterWithinInterval(T, S, T0, S0, a, st, iv);
    } else {
        // The zone's law up to the instant heating (cooling) stops, then passive: the fractions
        // freeze there (6.2.1 case 3; the memory is reset to that point, as beginStep does).
        const double Vs = V0 + (V1 - V0) * share;
        integrate(T, S, st, a, Interval(share * dt, V0, Vs));
        const PhaseFractions f = model_.fractions(T, S, st.status, st.mem, a);
        st.mem = PhaseMemory{S, T - a.dTtr_C, f.xi, f.xiS, model_.resistivity(f.xi, st.status, st.mem)};
        st.status = Transformation::Passive;
        st.T = T;
        st.sigma = S;
        st.xi = f.xi;
        st.xiS = f.xiS;
        integrate(T, S, st, a, Interval((1.0 - share) * dt, Vs, V1));
    }
    x(iT) = T;
    return S;
}

// One sample: the time update moves the sigma points over the interval (or, on the first
// sample, they are drawn from the current belief), the measurement update corrects the
// belief with R, and the posterior mean is settled as a wire and reported.
const Estimate& ManifoldUkf::step(const Sample& smp) {
    if (diverged_) {
        if (recorder_) {
            recorder_->emplace_back();
            recorder_->back().valid = false;
        }
        return markDiverged(smp);
    }
    PointCloud cloud;
    bool propagated = false;
    const bool linked = started_;
    if (started_) {
        const double dt = smp.t_s - lastT_;
        if (dt > 0) {
            if (propagate(smp, dt, cloud) == StepResult::Diverged) return markDiverged(smp);
            propagated = true;
        }
    }
    started_ = true;
    lastT_ = smp.t_s;
    const double V0 = propagated ? lastV_ : smp.V_sma_V;  // the interval's first voltage
    lastV_ = smp.V_sma_V;

    // First sample (or a repeated time stamp): points from the current belief.
    if (!propagated && pointsFromBelief(smp, cloud) == StepResult::Diverged) return markDiverged(smp);
    const CloudMoments m = momentsOf(cloud);
    estimate_.R_pred_ohm = m.R_ohm;
    OutputPosterior out;
    const kf::Gaussian<N> prior = belief_;
    if (update(smp, m, out) == StepResult::Diverged) {
        if (recorder_) {
            recorder_->emplace_back();
            recorder_->back().valid = false;
        }
        return markDiverged(smp);
    }
    clampParameters();
    if (recorder_) {
        record(smp, cloud, m, prior, propagated, out);
        recorder_->back().linked = linked;
    }

    // The posterior mean as a wire: sigma on the manifold, fractions by the closed forms.
    const ModelAdjust a = adjustOf(belief_.x);
    adjustX_ = belief_.x;
    adjust_ = a;
    followMean(smp, a, V0);
    return publish(smp, a, out);
}

void ManifoldUkf::record(const Sample& smp, const PointCloud& cloud, const CloudMoments& m, const kf::Gaussian<N>& prior,
                         bool propagated, const OutputPosterior& out) {
    ManifoldStepRecord r;
    r.xPred = prior.x;
    r.PPred = prior.P;
    r.xFilt = belief_.x;
    r.PFilt = belief_.P;
    r.propagated = propagated;
    // Without a time update the prior is the previous posterior itself: the link is P.
    r.C = propagated ? cloud.C : prior.P;
    // Cov(x, delta) of the prior from the points; the update moves it by -Pxz Pdz / S (for the
    // gain the filter used on x and the optimal one on delta: Pxd - K Pzd - Pxz L + K S L).
    const kf::SigmaPoints<N>& sp = cloud.sp;
    const Vec<N>& xMean = cloud.xMean;
    Vec<N> Pxd = Vec<N>::Zero();
    for (int i = 0; i < kPoints; ++i) Pxd += sp.wc(i) * (sp.X.col(i) - xMean) * (cloud.delta_mm(i) - m.delta_mm);
    if (std::isfinite(smp.R_meas_ohm) && lastS_ > 0) Pxd -= m.Pxz * (m.Pdz / lastS_);
    r.Pxd = Pxd;
    r.delta_mm = out.delta_mm;
    r.varDelta = out.var_delta;
    recorder_->push_back(r);
}

ManifoldUkf::StepResult ManifoldUkf::propagate(const Sample& smp, double dt, PointCloud& cloud) {
    kf::SigmaPoints<N>& sp = cloud.sp;
    // Zone status and segment memory for this interval, judged at the posterior mean.
    const ModelAdjust aMean = adjustNear(belief_.x, adjustX_, adjust_);
    model_.beginStep(meanWire_, lastV_, aMean);
    const Interval interval(dt, lastV_, smp.V_sma_V);
    if (haveFactor_) {
        // P is the last update's, whose Cholesky factor that update already took.
        spreadMoving(belief_.x, factor_, sp);
    } else if (pointsOfBelief(sp) == kf::Health::Diverged) {
        return StepResult::Diverged;
    }
    haveFactor_ = false;
    // The smoother's link: the spread points (around the posterior) against where they end up.
    Eigen::Matrix<double, N, kPoints> before;
    const Vec<N> xBefore = belief_.x;
    if (recorder_) before = sp.X;
    const int used = movingPoints();
    for (int i = 0; i < used; ++i) {
        Vec<N> xi = sp.X.col(i);
        const ModelAdjust a = adjustNear(xi, belief_.x, aMean);
        PointStart start;
        WireState st = pointState(meanWire_, xi(iT), a, lastV_, &start);
        const double sEnd = propagatePoint(xi, a, st, interval, start);
        sp.X.col(i) = xi;
        // The propagated points also serve the measurement update: the process noise
        // added below is orders of magnitude below their spread, so regenerating them
        // from the prior (twice the cost) changes nothing measurable.
        const PhaseFractions f = model_.fractions(xi(iT), sEnd, st.status, st.mem, a);
        cloud.R_ohm(i) = model_.wireResistance(xi(iT), sEnd, f.xi, st.status, st.mem, a) + model_.seriesResistance(a);
        cloud.delta_mm(i) = deltaFrom0(sEnd, a);
        cloud.sigma_MPa(i) = sEnd;
    }
    fillUnused(cloud);
    belief_.x = cloud.xMean = kf::sigmaMean<N, kPoints>(sp.X, sp.wm);
    belief_.P = kf::sigmaCovariance<N, kPoints>(sp.X, sp.wc, belief_.x);
    holdConstants(belief_.P);
    if (recorder_) {
        cloud.C.setZero();
        for (int i = 0; i < kPoints; ++i)
            cloud.C += sp.wc(i) * (before.col(i) - xBefore) * (sp.X.col(i) - belief_.x).transpose();
        // A constant's link to itself is its variance (the smoother leaves it where it is).
        holdConstants(cloud.C);
    }
    Vec<N> q;
    q << priors_.qT + boost_ * priors_.qTBoost, priors_.qLnAh, priors_.qLnAc, priors_.qdTtr, priors_.qRs, priors_.qLnKs;
    belief_.P.diagonal() += q * dt;
    // With the thesis scheme every weight is positive, so this is a sum of outer
    // products plus a non-negative diagonal: positive semi-definite by construction.
    // The update works from it and repairs its own result; next step's points
    // are spread from that (one Cholesky factor per step instead of three).
    if (!belief_.P.allFinite()) return StepResult::Diverged;
    kf::symmetrize<N>(belief_.P);
    return StepResult::Ok;
}

ManifoldUkf::StepResult ManifoldUkf::pointsFromBelief(const Sample& smp, PointCloud& cloud) {
    kf::SigmaPoints<N>& sp = cloud.sp;
    if (pointsOfBelief(sp) == kf::Health::Diverged) return StepResult::Diverged;
    cloud.xMean = kf::sigmaMean<N, kPoints>(sp.X, sp.wm);
    for (int i = 0; i < movingPoints(); ++i) {
        const Vec<N> xi = sp.X.col(i);
        const ModelAdjust a = adjustOf(xi);
        const WireState st = pointState(meanWire_, xi(iT), a, smp.V_sma_V);
        cloud.R_ohm(i) = model_.wireResistance(st.T, st.sigma, st.xi, st.status, st.mem, a) + model_.seriesResistance(a);
        cloud.delta_mm(i) = deltaFrom0(st.sigma, a);
        cloud.sigma_MPa(i) = st.sigma;
    }
    fillUnused(cloud);
    return StepResult::Ok;
}

void ManifoldUkf::fillUnused(PointCloud& cloud) const {
    for (int i = movingPoints(); i < kPoints; ++i) {
        cloud.sp.X.col(i) = cloud.sp.X.col(0);
        cloud.R_ohm(i) = cloud.R_ohm(0);
        cloud.delta_mm(i) = cloud.delta_mm(0);
        cloud.sigma_MPa(i) = cloud.sigma_MPa(0);
    }
}

ManifoldUkf::CloudMoments ManifoldUkf::momentsOf(const PointCloud& cloud) const {
    const kf::SigmaPoints<N>& sp = cloud.sp;
    CloudMoments m;
    m.R_ohm = (cloud.R_ohm.array() * sp.wm.transpose().array()).sum();
    m.delta_mm = (cloud.delta_mm.array() * sp.wm.transpose().array()).sum();
    m.sigma_MPa = (cloud.sigma_MPa.array() * sp.wm.transpose().array()).sum();
    const Vec<N>& xMean = cloud.xMean;
    for (int i = 0; i < kPoints; ++i) {
        const double dz = cloud.R_ohm(i) - m.R_ohm, dd = cloud.delta_mm(i) - m.delta_mm,
                     ds = cloud.sigma_MPa(i) - m.sigma_MPa;
        m.Pzz += sp.wc(i) * dz * dz;
        m.Pdd += sp.wc(i) * dd * dd;
        m.Pdz += sp.wc(i) * dd * dz;
        m.Pss += sp.wc(i) * ds * ds;
        m.Psz += sp.wc(i) * ds * dz;
        m.Pxz += sp.wc(i) * (sp.X.col(i) - xMean) * dz;
    }
    return m;
}

ManifoldUkf::StepResult ManifoldUkf::update(const Sample& smp, const CloudMoments& m, OutputPosterior& out) {
    out = {m.delta_mm, m.Pdd, m.sigma_MPa, m.Pss};
    if (!std::isfinite(smp.R_meas_ohm)) {
        estimate_.innov_ohm = 0;
        estimate_.nis = 0;
        estimate_.health = kf::Health::Skipped;
        return StepResult::Ok;
    }
    const double S = m.Pzz + measurementVariance(smp, settings_);
    lastS_ = S;
    const double innov = smp.R_meas_ohm - m.R_ohm;
    if (priors_.qTBoost > 0) {
        innovAvg_ += priors_.boostRate * (innov / std::sqrt(S) - innovAvg_);
        boost_ = std::clamp((std::abs(innovAvg_) - priors_.boostThreshold) / priors_.boostThreshold, 0.0, 1.0);
    }
    Vec<N> K = m.Pxz / S;
    if (meanWire_.status == Transformation::Passive && priors_.freezeInPassive) {
        // Outside the transformation strips the resistance carries next to no information
        // on h, Cv, the temperature shift or the stiffness (dR/dlnKs ~ 0.03 ohm there), so
        // any gain on them would only feed sigma-point artefacts and noise into the
        // parameters. They are treated as "consider" states (Schmidt-Kalman) there: no
        // update, but their uncertainty still shapes T's and R_s's.
        K(iAh) = K(iAc) = K(iD) = K(iKs) = 0.0;
    }
    const kf::Gaussian<N> backup = belief_;
    belief_.x += K * innov;
    // P+ = P - K Pxz^T - Pxz K^T + K S K^T: valid for any gain (equals P - Pxz Pxz^T / S
    // for the optimal one).
    belief_.P += -K * m.Pxz.transpose() - m.Pxz * K.transpose() + S * K * K.transpose();
    const kf::Health h = kf::ensurePositiveDefinite<N>(belief_.P, 1e-12, nullptr, &factor_);
    if (h == kf::Health::Diverged || !belief_.x.allFinite()) {
        belief_ = backup;
        diag_.report(kf::Health::Diverged, "manifold-ukf update", "non-finite posterior; step undone");
        return StepResult::Diverged;
    }
    haveFactor_ = true;
    if (h == kf::Health::Recovered) diag_.report(h, "manifold-ukf update", "P repaired");
    estimate_.health = h;
    estimate_.innov_ohm = innov;
    estimate_.nis = innov * innov / S;
    out.var_delta = std::max(0.0, m.Pdd - m.Pdz * m.Pdz / S);
    out.delta_mm = m.delta_mm + m.Pdz / S * innov;
    out.sigma_MPa = m.sigma_MPa + m.Psz / S * innov;
    out.var_sigma = std::max(0.0, m.Pss - m.Psz * m.Psz / S);
    return StepResult::Ok;
}

void ManifoldUkf::clampParameters() {
    // Keep the parameters physical (a wild innovation must not flip a scale's sign).
    belief_.x(iAh) = std::clamp(belief_.x(iAh), std::log(0.3), std::log(3.0));
    if (priors_.learnsSigma0()) belief_.x(iAc) = std::clamp(belief_.x(iAc), -50.0, 50.0);  // MPa
    else belief_.x(iAc) = std::clamp(belief_.x(iAc), std::log(0.5), std::log(2.0));
    belief_.x(iD) = std::clamp(belief_.x(iD), -25.0, 25.0);
    belief_.x(iRs) = std::clamp(belief_.x(iRs), -3.0, 3.0);
    belief_.x(iKs) = std::clamp(belief_.x(iKs), std::log(0.5), std::log(2.0));
}

WireState ManifoldUkf::meanAfterInterval(double T, const ModelAdjust& a, double V0, double V) const {
    const bool reverse = meanWire_.status == Transformation::Reverse;
    if (meanWire_.status == Transformation::Passive || reverse != (std::abs(V) < std::abs(V0)))
        return pointState(meanWire_, T, a, V);
    // The zone at the interval's start point, judged with the voltage at its end: passive
    // means the net power left the zone's sign during the interval (the start point is inside
    // the strip: propagate() classified it there with the first voltage).
    WireState held = meanWire_;
    model_.beginStep(held, V, a);
    if (held.status != Transformation::Passive) return pointState(meanWire_, T, a, V);
    const WireState law = pointState(meanWire_, T, a, V);
    // The plant's wire went passive at the switch with the fractions it had there, which lie
    // between the start's and the law's at the new T. Where the law has run them backwards (the
    // reverse law at the cooler temperature after a switch-off gives more martensite: xi 0.131 ->
    // 0.151 on h1.3, square-10s; docs/offline-estimators.md) the start's fractions are held.
    const bool backwards = reverse ? law.xi > meanWire_.xi : law.xi < meanWire_.xi;
    if (!backwards) return law;
    held.T = T;
    settleOnManifold(held, a);  // passive: sigma on the manifold with the held fractions
    model_.beginStep(held, V, a);
    return held;
}

void ManifoldUkf::freezeAtFinishLine(const WireState& before, const ModelAdjust& a, double V) {
    // Past the Mf line the forward law holds xi at 1 but keeps xiS at xi'(sigma), which goes on
    // moving with sigma as the wire cools: the plant's wire goes passive at its first sub-step past
    // the line (within 1 ms) and freezes xiS there, the mean wire at the first sample past it (up to
    // 10 ms later), and every later passive sample takes the mean's memory: noise-free square-10s,
    // xiS 0.65647 against the plant's 0.65689 on the cold plateau (docs/decisions.md, entry 77).
    // The crossing by bisection on T along the law (a few manifold solves, once per forward exit).
    if (meanWire_.status != Transformation::Passive) return;
    const auto& m = model_.material();
    const auto pastMf = [&](const WireState& c) { return c.sigma - (c.T - a.dTtr_C - m.Mf) * m.CM > 0; };
    if (!pastMf(meanWire_) || pastMf(before)) return;
    const auto lawAt = [&](double T) {
        WireState c = before;
        c.T = T;
        settleOnManifold(c, a);
        return c;
    };
    double inside = before.T, past = meanWire_.T;
    for (int it = 0; it < 30; ++it) {
        const double mid = 0.5 * (inside + past);
        (pastMf(lawAt(mid)) ? past : inside) = mid;
    }
    WireState c = lawAt(past);
    c.mem = PhaseMemory{c.sigma, c.T - a.dTtr_C, c.xi, c.xiS, model_.resistivity(c.xi, c.status, c.mem)};
    c.status = Transformation::Passive;
    c.T = meanWire_.T;
    settleOnManifold(c, a);  // passive: sigma at the new T with the fractions frozen at the line
    model_.beginStep(c, V, a);
    meanWire_ = c;
}

void ManifoldUkf::followMean(const Sample& smp, const ModelAdjust& a, double V0) {
    const WireState before = meanWire_;
    meanWire_ = meanAfterInterval(belief_.x(iT), a, V0, smp.V_sma_V);
    if (before.status == Transformation::Forward) freezeAtFinishLine(before, a, smp.V_sma_V);
    if (meanWire_.status != Transformation::Passive) pausedSince_s_ = NAN;
    else if (!std::isfinite(pausedSince_s_)) pausedSince_s_ = smp.t_s;
    if (meanWire_.status != Transformation::Passive) {
        lastActiveStatus_ = meanWire_.status;
        lastActiveMem_ = meanWire_.mem;
    } else if (lastActiveStatus_ != Transformation::Passive && pausedInsideStrip(model_, meanWire_, lastActiveStatus_, a) &&
               pausedFor(smp.t_s) >= kPause_s) {
        // The mean has stood passive inside the strip of its last segment for a while: the net
        // power left the zone's sign there (heating fell inside the reverse strip, cooling was
        // cut inside the forward one) - a pause, not a wire leaving the strip. The plant's wire
        // resets its memory at every passive sub-step (6.2.1 case 3), so when the drive resumes,
        // its transformation starts a fresh segment from where it paused - whose cosine law
        // starts with zero slope - and never resumes the old one. A wire held by a controller
        // inside the transformation pauses every few blocks; resuming the old segment made the
        // filter transform faster than the wire at each of them (beam, sine set-point, the laser
        // loop, seed 21: the nominal hypothesis' xi 0.004 ahead 0.2 s after the pause at
        // 11.05 s, 0.3 mm of displacement by 12 s; docs/decisions.md, 49). Those pauses last a
        // DAQ block or more (the drive changes once per block: 5-26 samples there). Near the end
        // of a transformation at a steady drive the mean's own temperature, moved by the R noise,
        // flips the sign of its net power for 1-4 samples where the plant's wire (whose power
        // goes to 0 from the zone's side) does not pause at all; forgetting the segment at those
        // cost thesis-partial, h x 0.9, seed 1 0.0058 -> 0.0116 mm RMSE. Hence kPause_s.
        lastActiveStatus_ = Transformation::Passive;
    } else if (lastActiveStatus_ != Transformation::Passive) {
        // The last segment describes the mean's history only while its law still gives the
        // mean's own fractions. Once the mean has gone back through the strip (a pause, then
        // heating after a forward segment), the segment is over for every hypothesis: in
        // the plant any passive step starts a fresh one. A segment kept past that point is
        // picked up again cycles later: a fully martensitic wire whose heating peaks inside
        // the forward strip would take the previous cycle's segment there, its xiS would go
        // to where that segment's law puts the point, and the displacement would jump
        // 0.02 mm in one sample (thesis-decaying at 55.4 s; pinned by the test
        // AHeatingPeakInsideTheForwardStripStartsAFreshSegment).
        // Any threshold from 1e-3 to 3e-2 gives the same figures on the cases (on the
        // decaying sine the gap grows to 0.06-1 in each passive stretch); 1e-3 costs one
        // rig-like run 4 %, hence 1e-2 (docs/decisions.md).
        constexpr double kSegmentGap = 1e-2;
        const PhaseFractions f = model_.fractions(meanWire_.T, meanWire_.sigma, lastActiveStatus_, lastActiveMem_, a);
        if (std::max(std::abs(f.xi - meanWire_.xi), std::abs(f.xiS - meanWire_.xiS)) > kSegmentGap)
            lastActiveStatus_ = Transformation::Passive;
    }
}

const Estimate& ManifoldUkf::publish(const Sample& smp, const ModelAdjust& a, const OutputPosterior& out) {
    estimate_.t_s = smp.t_s;
    estimate_.T_C = meanWire_.T;
    estimate_.sigma_MPa = meanWire_.sigma;
    estimate_.xi = meanWire_.xi;
    estimate_.xiS = meanWire_.xiS;
    estimate_.delta_mm = deltaFrom0(meanWire_.sigma, a);
    if (priors_.outputFromPoints) {
        estimate_.delta_mm = out.delta_mm;
        estimate_.sigma_MPa = out.sigma_MPa;
    }
    // A transformation leaves its fractions frozen, and with them whatever the belief did not
    // know about them: every sigma point of a passive step takes the mean's segment memory, so
    // the cloud's spread of delta shrinks to the elastic part at once, while the error the
    // transformation left stays. The band therefore keeps, through the passive stretch that
    // follows, at least the variance it had at the transformation's last step (docs/decisions.md,
    // 13): on the rig chain, seeds 1-3, the share of truth inside ±2σ after a forward
    // transformation went from 0.25 to 0.91 (band without floors; scripts/band_by_zone.py --without-floors).
    double var = out.var_delta;
    if (priors_.holdTransformationBand) {
        if (meanWire_.status != Transformation::Passive) varHeld_ = out.var_delta;
        else var = std::max(var, varHeld_);
    }
    estimate_.delta_sd_mm = std::sqrt(var + priors_.deltaFloor_mm * priors_.deltaFloor_mm);
    estimate_.P_T = belief_.P(iT, iT);
    estimate_.P_sigma = out.var_sigma;
    estimate_.zone = static_cast<int>(meanWire_.status);
    estimate_.params = {a.hScale, a.cvScale, a.dTtr_C, a.Rseries_ohm, a.stiffScale, 0.0};
    // Scales are learned as logarithms: sd(a) ~ a sd(ln a) (first order).
    const auto sd = [this](int i) { return std::sqrt(std::max(0.0, belief_.P(i, i))); };
    // Under P the Cv slot is the pre-stress shift: Cv is the set's, exactly.
    estimate_.paramsSd = {a.hScale * sd(iAh), priors_.learnsSigma0() ? 0.0 : a.cvScale * sd(iAc), sd(iD), sd(iRs), a.stiffScale * sd(iKs),
                          std::numeric_limits<double>::quiet_NaN()};
    estimate_.diverged = false;
    return estimate_;
}

} // namespace sma::est
