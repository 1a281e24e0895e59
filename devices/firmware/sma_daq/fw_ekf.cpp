#include "fw_ekf.h"

#include <math.h>
#include <string.h>

#include "fw_params.h"

namespace {
const uint8_t kMaxSubsteps = 10;  // 10 Hz at the slowest rate the firmware streams

struct Aug {
    bool on;
    fw_real alpha1, alpha2;
};

// x > lo ? x : lo for a finite x; on the board by the bit patterns' integer order (a float compare
// is a ~60-cycle call: docs/decisions.md 60, 66).
inline bool above(fw_real x, fw_real lo) {
#ifndef FW_REAL
    return fwOrderKey(x) > fwOrderKey(lo);
#else
    return x > lo;
#endif
}
inline fw_real atLeast(fw_real x, fw_real lo) { return above(x, lo) ? x : lo; }
inline fw_real within(fw_real x, fw_real lo, fw_real hi) { return above(lo, x) ? lo : (above(x, hi) ? hi : x); }

// A step's sizes from its whole milliseconds: dt, 1/dt, the substeps of at most FW_MAX_STEP_S
// (ceil(dt / max - 0.05), ThesisFilterModel::propagate), their h, (b)'s q dt^2. At 100 Hz
// every step has the same 10 ms, so the conversion, the two divides and the products are taken
// once, not at every sample (~1 k cycles a step; docs/decisions.md 66).
struct StepSize {
    int32_t dms;
    fw_real dt, invDt, h, qdt2;
    uint8_t n;
};
StepSize g_size = {0, 0.0f, 0.0f, 0.0f, 0.0f, 1};

const StepSize& stepSize(int32_t dms) {
    if (dms != g_size.dms) {
        g_size.dms = dms;
        const fw_real dt = 1e-3f * (fw_real)dms, q = dt * (1.0f / FW_MAX_STEP_S) - 0.05f;
        uint8_t n = 1;
        while (n < kMaxSubsteps && (fw_real)n < q) ++n;
        g_size.dt = dt;
        g_size.invDt = 1.0f / dt;
        g_size.n = n;
        g_size.h = dt / n;
        g_size.qdt2 = FW_Q * dt * dt;
    }
    return g_size;
}

// ekf-aug's scales of h and Cv at T (6.33-6.34, floored).
__attribute__((noinline)) FwAdjust augAdjust(const Aug& aug, fw_real T) {
    FwAdjust a = {1.0f, 1.0f, false};
    a.hScale = atLeast(1.0f + aug.alpha1 * (T - FW_T_AMB), FW_AUG_MIN_SCALE);
    a.cvScale = atLeast(1.0f + aug.alpha2, FW_AUG_MIN_SCALE);
    return a;
}

// {1, 1, unit} for the 2-state form without a call (~0.13 k cycles each, two a step: decision 66).
inline FwAdjust adjustAt(const Aug& aug, fw_real T) {
    if (aug.on) return augAdjust(aug, T);
    FwAdjust unit;  // member by member: as an initialiser it would be a copy of a constant in RAM
    unit.hScale = unit.cvScale = 1.0f;
    unit.unit = true;
    return unit;
}

FwAdjust adjustOf(const FwEkf* e) {
    const Aug aug = {e->form == FW_EKF_AUG, e->x[2], e->x[3]};
    return adjustAt(aug, e->x[0]);
}

// The rates near x0 over one step, f(x, V) = a(x) + b(x) V^2 with a and b to first order in
// x - x0 (3.51-3.52): exact in the voltage, and off the full model only by the curvature of the
// rates over one step's change of state (about 0.1 C, 0.5 MPa), far below what the filter
// resolves; one model evaluation and its analytic Jacobian per step instead of the 8 of the host's
// Dormand-Prince on the full model (docs/decisions.md 31, 44).
typedef FwLinear Linear;

// At the wire's committed point, from its cached FwKin, with the adjustment a there; d hScale / dT =
// alpha1 where 6.33's scale is not floored.
inline void linearizeWith(Linear* L, const FwWire& w, const Aug& aug, const FwAdjust& a, FwHostColumn* hc) {
    const fw_real dH = aug.on && above(a.hScale, FW_AUG_MIN_SCALE) ? aug.alpha1 : 0.0f;  // the scale above its floor
    fwLinearize(w, a, dH, L, hc);
}
inline void linearize(Linear* L, const FwWire& w, const Aug& aug, FwHostColumn* hc) {
    linearizeWith(L, w, aug, adjustAt(aug, w.T), hc);
}

// The first (sub)step starts at L's own point (the posterior, which fwCommit made the wire's), so
// w(0) = 0 and d1 = c0 exactly: atPoint skips A w(0), 4 multiplies and 6 adds of zeros. A0: the
// rates' Jacobian A = Aa + Ab va^2 there, when predict has it already (va is the interval's V0),
// else 0 and taylorStep forms it (decision 55: the same numbers, less repeated work).
struct Span {
    fw_real h, va, s;  // the step, the voltage at its start, dV/dt
    fw_real va2;  // va^2 (predict's V^2 for the first substep)
    bool atPoint;
    const fw_real (*A0)[2];
    bool h3;  // the polynomial to h^3 (ekf-aug), else to h^2
};

// One step of (T, sigma) over h on the linearised rates with the voltage va + s t:
// w' = c(t) + A w, w = x - x0, c(t) = a0 + b0 V(t)^2 (a quadratic in t), A = Aa + Ab va^2. Its Taylor
// polynomial w(h) = w(0) + h d1 + h^2/2 d2 + h^3/6 d3, d1 = c0 + A w(0), d2 = c1 + A d1,
// d3 = 2 c2 + A d2, to h^3 for ekf-aug, to h^2 for ekf-explicit. The host's Dormand-Prince step
// (3.6.1.2, numerics/runge_kutta.h) computes the same polynomial to h^5; the terms left out are
// (h |A|)^4 / 24 or (h |A|)^3 / 6 of the step's change, |h A| < 0.2 at 100 Hz: at most ~1e-3 of a
// zone step's 0.1-0.5 C, ~1e-6 of a passive one (|h A| ~ 0.02). (a)'s h^3 term moved its agreement
// with the host's by nothing measurable; (b)'s zone-entry transients (decisions 46, 53) are on a
// knife's edge at the same size of change, so it keeps it (docs/decisions.md 71). Keeping A at va
// instead of following V(t)^2 through the step changes w by h^2 |Ab| d(V^2) |w|, below 1e-7 C.
// The Taylor coefficients d1-d3 are kept in *d (d3 = 0 for h^2): the polynomial's derivative at h,
// the linear model's rates at the step's end, is formed from them only for curvatureCorrection, in
// the few steps that take it (decision 55).
struct Taylor {
    fw_real d1[2], d2[2], d3[2];
};

// What the covariance computed of the mean's first substep, from the same operands in the same
// operations: r.u = A00 + A01 F5 (a frozen wire's covarianceAlongU). taylorStep takes it where it
// has predict's A (Span::A0) (docs/decisions.md 79); later substeps have
// another point. (b)'s dT/dt there was shared too; its 88 bytes went to decision 80's curvature term.
struct Shared {
    fw_real lambda;
};
Shared g_shared;

__attribute__((noinline)) void taylorStep(fw_real* y, const Linear& L, const Span& p, Taylor* d) {
    const fw_real h = p.h, s = p.s, va2 = p.va2;
    fw_real A[2][2];
    if (p.A0) {
        memcpy(A, p.A0, sizeof A);
    } else {
        for (uint8_t i = 0; i < 2; ++i)
            for (uint8_t j = 0; j < 2; ++j) A[i][j] = L.Aa[i][j] + L.Ab[i][j] * va2;
    }
    const fw_real A00 = A[0][0], A01 = A[0][1];
    // d(V^2)/dt, and d2(V^2)/dt2 and h/3 for the h^3 term alone ((a) computes neither: the same
    // numbers, ~0.3 k cycles a step less with va^2 taken from predict; docs/decisions.md 79)
    const fw_real c1f = fwTwice(p.va) * s, c2f = p.h3 ? fwTwice(s) * s : 0.0f;
    const fw_real h2 = fwHalf(h), h3 = p.h3 ? h * (1.0f / 3.0f) : 0.0f;  // Horner: h (d1 + h/2 (d2 + h/3 d3))
    if (L.frozen) {
        // A frozen wire (passive, or nothing left to transform) moves along u = [1, F5] only: A = u r^T
        // (r = A's T row) and c(t) is along u too, so w = u theta, theta' = lambda theta + c_T(t),
        // lambda = r.u: the same polynomial on the T row, ~20 operations instead of ~45, its sigma
        // row F5 times it up to rounding (docs/decisions.md 60). d is not kept: zoneStep corrects
        // no frozen step (a frozen zone's Z is at 1 or outside the zone).
        const fw_real F5 = L.f0.F5, lambda = p.A0 ? g_shared.lambda : A00 + A01 * F5;
        fw_real d1 = L.f0.aT + L.f0.bT * va2;
        if (!p.atPoint) d1 = d1 + A00 * (y[0] - L.T0) + A01 * (y[1] - L.S0);
        const fw_real d2 = L.f0.bT * c1f + lambda * d1;
        fw_real inner = d2;  // d2 + h/3 d3 to h^3, d2 to h^2 (no operations on zeros)
        if (p.h3) inner = d2 + h3 * (L.f0.bT * c2f + lambda * d2);
        const fw_real inc = h * (d1 + h2 * inner);
        y[0] += inc;
        y[1] += F5 * inc;
        return;
    }
    // Row by row (T, sigma): the same operations in the same order as written out, in less flash.
    const fw_real b[2] = {L.f0.bT, L.f0.bS};
    d->d1[0] = L.f0.aT + b[0] * va2;
    d->d1[1] = L.f0.aS + b[1] * va2;
    if (!p.atPoint) {
        const fw_real w0[2] = {y[0] - L.T0, y[1] - L.S0};
        for (uint8_t i = 0; i < 2; ++i) d->d1[i] = d->d1[i] + A[i][0] * w0[0] + A[i][1] * w0[1];
    }
    for (uint8_t i = 0; i < 2; ++i) d->d2[i] = b[i] * c1f + A[i][0] * d->d1[0] + A[i][1] * d->d1[1];
    for (uint8_t i = 0; i < 2; ++i) {
        fw_real inner = d->d2[i];
        d->d3[i] = 0.0f;
        if (p.h3) {
            d->d3[i] = b[i] * c2f + A[i][0] * d->d2[0] + A[i][1] * d->d2[1];
            inner = d->d2[i] + h3 * d->d3[i];
        }
        y[i] += h * (d->d1[i] + h2 * inner);
    }
}

// The linearised rates' error at the step's end y, taken back into the step: the rates there
// with the segment frozen (as the host's Dormand-Prince stages see them, 3.6.1.2) minus the
// linear model's, e, times h weight. Where the error grows as the square of the distance from x0
// (the rates' curvature) it is about e (t / h)^2 over the step: weight 1/3. At the reverse zone's
// end the curvature is large: B.27's capacity has a latent part ~ sin pi Z (3.64-3.66), which
// changes by pi cot(pi Z) dZ of itself a step, ~60 % at Z = 0.97 with dZ = 0.018; without this the
// mean drifted from the host's by ~0.02 MPa there (docs/decisions.md 53).
__attribute__((noinline)) void curvatureCorrection(fw_real* y, const Taylor& d, const FwSegment& seg, const Aug& aug,
                                                   const Span& p, fw_real weight) {
    const fw_real vb = p.va + p.s * p.h;
    const FwRates f = fwRatesAt(fwRatesAB(y[0], y[1], seg, adjustAt(aug, y[0])), vb * vb);
    const fw_real h = p.h, hw = h * weight;
    const fw_real h2 = fwHalf(h);
    y[0] += hw * (f.dT - (d.d1[0] + h * (d.d2[0] + h2 * d.d3[0])));  // minus the linear model's rate at h
    y[1] += hw * (f.dsigma - (d.d1[1] + h * (d.d2[1] + h2 * d.d3[1])));
}

// One (sub)step of the mean from the wire's point y, w (passive: taylorStep alone; decision 53's
// corrections are for zone steps only). The host's Dormand-Prince step
// evaluates the model at its stages, where the closed forms (2.22, 2.27) are clamped once Z
// passes 1: the rates' derivative has a kink there (psi ~ sin pi Z reaches 0, its slope does
// not), and the linearised rates carry the zone's psi on past it with the wrong sign. Their error
// then grows linearly from the crossing (tau of the step, Z linear along it) to e at the end, so
// h e (1 - tau) / 2 is taken back: the end's rates are the clamped ones, an evaluation without a
// transcendental function. Splitting the step there (a second linearisation at the crossing)
// agreed 2x closer but cost ekf-aug 10.2 ms at the reverse zone's end: samples skipped
// (docs/decisions.md 53).
// The Z of the segment at the prior's point, where the last zoneStep left y uncorrected (else NaN):
// correct's measurement takes it rather than compute it again (docs/decisions.md 74).
fw_real g_priorZ = NAN;

__attribute__((noinline)) void zoneStep(fw_real* y, const Linear& L, const FwWire& w, const Aug& aug, const Span& p) {
    Taylor d;
    taylorStep(y, L, p, &d);
    g_priorZ = NAN;
    if (w.seg.status == FW_PASSIVE) return;
    const fw_real Z0 = w.kin.Z, Z1 = fwZoneZ(w.seg, y[0], y[1]);  // Z0 = 1, Z1 = 0: nothing left
    g_priorZ = Z1;
    if (above(1.0f, Z0) && above(Z1, 1.0f)) {  // Z0 < 1 < Z1 (integer compares: above)
        g_priorZ = NAN;
        curvatureCorrection(y, d, w.seg, aug, p, 0.5f * (Z1 - 1.0f) / (Z1 - Z0));
        return;
    }
    // Where the curvature matters: the reverse zone's last 30 % (the capacity's latent part,
    // ~sin pi Z, changes by pi cot(pi Z) dZ of itself a step), for ekf-explicit: the evaluation
    // costs ~1.0 ms, which ekf-aug's reverse steps (6.5 ms) cannot take without skipping samples;
    // in every zone step it cost (b) 1.6 ms a forward step, 11.8 ms at worst (decision 53).
    if (!aug.on && w.seg.status == FW_REVERSE && above(Z0, 0.7f) && above(1.0f, Z0)) {
        g_priorZ = NAN;
        curvatureCorrection(y, d, w.seg, aug, p, 1.0f / 3.0f);
    }
}

// The mean over dt in substeps (ThesisFilterModel::propagate): later substeps re-classify a copy
// of the wire at their start; the posterior's linearisation *L serves them while the zone stays
// (a longer interval, e.g. after a lost sample, then costs no more rate evaluations: a slow step
// must not make the next one slower), a new zone is linearised where it starts, into *L. Leaves
// in e->wire.seg the segment the prior belongs to. Its own frame (the wire's copy) is only on the
// stack for an interval longer than one substep.
__attribute__((noinline)) void propagateSubsteps(FwEkf* e, fw_real* y, Linear* L, const StepSize& z, fw_real V0,
                                                 fw_real s, const fw_real (*A0)[2]) {
    const uint8_t n = z.n;
    const fw_real h = z.h;
    const Aug aug = {e->form == FW_EKF_AUG, e->x[2], e->x[3]};
    FwWire w = e->wire;
    fw_real va = V0;
    for (uint8_t i = 0; i < n; ++i, va += s * h) {
        if (i > 0) {
            const uint8_t zone = w.seg.status;
            fwCommit(&w, y[0], y[1], va * va, adjustAt(aug, y[0]));
            if (w.seg.status != zone) linearize(L, w, aug, 0);
        }
        // later substeps: another y and va, maybe L
        const Span p = {h, va, s, va * va, i == 0, i == 0 ? A0 : 0, aug.on};
        zoneStep(y, *L, w, aug, p);
    }
    e->wire.seg = w.seg;  // the prior's segment
}

// A0: L's A at V0 (0: none). The prior's segment: the wire's, which one substep leaves as it is
// (no copy of it there: ~0.4 k cycles a step; docs/decisions.md 66).
void propagate(FwEkf* e, fw_real* y, Linear* L, const StepSize& z, fw_real V0, fw_real V2, fw_real V1,
               const fw_real (*A0)[2]) {
    const fw_real s = (V1 - V0) * z.invDt;  // dV/dt, the voltage linear between the samples
    if (z.n > 1) {
        propagateSubsteps(e, y, L, z, V0, s, A0);
        return;
    }
    const Aug aug = {e->form == FW_EKF_AUG, e->x[2], e->x[3]};
    const Span p = {z.dt, V0, s, V2, true, A0, aug.on};
    zoneStep(y, *L, e->wire, aug, p);  // one substep: the usual 100 Hz interval
}

// P- = J P J^T for J = [J_top; 0 I] (the [T, sigma] rows; rows 3-4 of (b)'s J are the identity's),
// n = 2 or 4: the top rows of J P, then the top-left block (J P J^T)_{i,j<2} and (J P J^T)_{i<2,j>=2}
// = (J P)_{ij}. Loops: one routine for both forms' zone steps (flash; docs/decisions.md 60).
__attribute__((noinline)) void sandwich(FwEkf* e, const fw_real J[2][4]) {
    const uint8_t n = e->form == FW_EKF_AUG ? 4 : 2;  // e->n, as the compiler can see it
    fw_real JP[2][4];  // top rows of J P
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < n; ++j) {
            fw_real s = J[i][0] * e->P[0][j];
            for (uint8_t k = 1; k < n; ++k) s += J[i][k] * e->P[k][j];
            JP[i][j] = s;
        }
    fw_real top[3];  // (J P J^T) 00, 10, 11: the top-left block, symmetric
    for (uint8_t i = 0, m = 0; i < 2; ++i)
        for (uint8_t j = 0; j <= i; ++j, ++m) {
            fw_real s = JP[i][0] * J[j][0];
            for (uint8_t k = 1; k < n; ++k) s += JP[i][k] * J[j][k];
            top[m] = s;
        }
    e->P[0][0] = top[0];
    e->P[0][1] = e->P[1][0] = top[1];
    e->P[1][1] = top[2];
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 2; j < n; ++j) e->P[i][j] = e->P[j][i] = JP[i][j];
}

// (a): J = I + Z + Z^2/2 of Z = A dt, the DP stability polynomial (ThesisEkfExplicit::predict) to
// the order of the mean's step (the Z^3/6 left out is < 2e-3 of J at |Z| < 0.2; no change in the
// agreement: docs/decisions.md 71), by Cayley-Hamilton: Z^2 = tr Z - det I, so J = alpha I + beta Z
// with alpha = 1 - det/2, beta = 1 + tr/2. Then P- = J P J^T (+ q I).
__attribute__((noinline)) void covarianceExplicit(FwEkf* e, const fw_real A[2][2], fw_real dt) {
    const fw_real Z00 = A[0][0] * dt, Z01 = A[0][1] * dt, Z10 = A[1][0] * dt, Z11 = A[1][1] * dt;
    const fw_real tr = Z00 + Z11, det = Z00 * Z11 - Z01 * Z10;
    const fw_real alpha = 1.0f - fwHalf(det), beta = 1.0f + fwHalf(tr);
    const fw_real J[2][4] = {{alpha + beta * Z00, beta * Z01, 0.0f, 0.0f}, {beta * Z10, alpha + beta * Z11, 0.0f, 0.0f}};
    sandwich(e, J);  // + q I: covariance()
}

// (b): J = [B C; 0 I] with B = I + M1 + M1^2/2, C = M2 + M1 M2/2 (M = A dt, 6.30; rows 3-4 of A
// are zero), P- = J P J^T (+ augNoise: 6.29, 6.31, 6.42).
__attribute__((noinline)) void covarianceAug(FwEkf* e, const fw_real A[2][4], fw_real dt) {
    // B = I + M1 + M1^2/2 written out (M1^2 by its four products), C = (I + M1/2) M2.
    const fw_real m00 = A[0][0] * dt, m01 = A[0][1] * dt, m10 = A[1][0] * dt, m11 = A[1][1] * dt;
    const fw_real hm01 = fwHalf(m01), hm10 = fwHalf(m10);  // 0.5 m01, 0.5 m10: used twice each
    const fw_real pr = hm01 * m10, ht = 1.0f + fwHalf(m00 + m11);
    const fw_real n00 = 1.0f + fwHalf(m00), n11 = 1.0f + fwHalf(m11);
    fw_real J[2][4];
    J[0][0] = 1.0f + m00 * n00 + pr;
    J[0][1] = m01 * ht;
    J[1][0] = m10 * ht;
    J[1][1] = 1.0f + m11 * n11 + pr;
    for (uint8_t j = 2; j < 4; ++j) {
        const fw_real a0 = A[0][j] * dt, a1 = A[1][j] * dt;
        J[0][j] = n00 * a0 + hm01 * a1;
        J[1][j] = hm10 * a0 + n11 * a1;
    }
    sandwich(e, J);
}

// (b)'s process noise: + q dt^2 (Lambda Lambda^T + diag(0, 1, 1, 1)) (6.29, 6.42); alongU: the
// Lambda Lambda^T part is covarianceAlongU's already, the diagonal's alone here.
__attribute__((noinline)) void augNoise(FwEkf* e, const fw_real lambda[2], fw_real qd, bool alongU) {
    if (alongU) {
        e->P[1][1] += qd;
    } else {
        const fw_real ql0 = qd * lambda[0];
        e->P[0][0] += ql0 * lambda[0];
        e->P[0][1] += ql0 * lambda[1];
        e->P[1][0] = e->P[0][1];
        e->P[1][1] += qd * (lambda[1] * lambda[1] + 1.0f);
    }
    e->P[2][2] += qd;
    e->P[3][3] += qd;
}

// Both forms' J P J^T for a frozen wire (taylorStep's L.frozen): A's rows [T, sigma] are u r^T with
// u = [1, F5] (ekf-aug's alpha columns too: 6.41), so Z = dt A = u v^T, Z^2 = tau Z with
// tau = v.u, and J = I + c Z to the order of the general forms: c = 1 + tau/2 for (a)'s DP
// polynomial to Z^2 and (b)'s 6.30. J P J^T = P + u g^T + g u^T + t u u^T with
// g = c P v, t = c v.g: (a) ~30 operations instead of ~48, (b) ~55 instead of ~130
// (docs/decisions.md 60).
__attribute__((noinline)) void covarianceAlongU(FwEkf* e, const fw_real r[4], fw_real F5, fw_real dt, fw_real tNoise) {
    const uint8_t n = e->form == FW_EKF_AUG ? 4 : 2;  // e->n, as the compiler can see it
    // g = c P v = P w and t = c v.g = w.g with w = (c dt) r: v itself is never formed, n - 1 multiplies
    // fewer and no c t (the same J P J^T to rounding).
    const fw_real lambda = r[0] + r[1] * F5;
    g_shared.lambda = lambda;  // taylorStep's frozen step
    const fw_real tau = dt * lambda;
    const fw_real cdt = (1.0f + fwHalf(tau)) * dt;
    fw_real w[4], g[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (uint8_t i = 0; i < n; ++i) w[i] = cdt * r[i];
    for (uint8_t i = 0; i < n; ++i) {
        fw_real acc = e->P[i][0] * w[0];
        for (uint8_t k = 1; k < n; ++k) acc += e->P[i][k] * w[k];
        g[i] = acc;
    }
    fw_real t = w[0] * g[0];
    for (uint8_t i = 1; i < n; ++i) t += w[i] * g[i];
    if (!fwIsZero(tNoise)) t += tNoise;  // (b)'s process noise along u u^T (covariance)
    // u_0 = 1: dP_00 = 2 g0 + t, dP_01 = g1 + F5 (g0 + t), dP_11 = F5 (2 g1 + t F5), dP_0j = g_j,
    // dP_1j = F5 g_j (j >= 2).
    const fw_real q0 = g[0] + t;
    e->P[0][0] += g[0] + q0;
    e->P[0][1] = e->P[1][0] = e->P[0][1] + (g[1] + F5 * q0);
    e->P[1][1] += F5 * (g[1] + (g[1] + t * F5));
    for (uint8_t j = 2; j < n; ++j) {
        e->P[0][j] = e->P[j][0] = e->P[0][j] + g[j];
        e->P[1][j] = e->P[j][1] = e->P[1][j] + F5 * g[j];
    }
}

// P- of either form from the posterior's linearisation L and A at V0 (hc's column in it).
__attribute__((noinline)) void covariance(FwEkf* e, const Linear& L, const fw_real A[2][2], fw_real V2, const StepSize& z) {
    const fw_real dt = z.dt;
    const fw_real F5 = L.f0.F5;
    if (e->form != FW_EKF_AUG) {
        if (L.frozen) covarianceAlongU(e, A[0], F5, dt, 0.0f);
        else covarianceExplicit(e, A, dt);
        e->P[0][0] += FW_Q;
        e->P[1][1] += FW_Q;
        return;
    }
    // The alpha columns of A (6.41) and Lambda (6.42) from the model's own pieces: h enters
    // the loss and Cv the capacity linearly, d/d alpha of (joule - hs loss)/cap (6.33-6.34).
    const fw_real dT0 = L.f0.aT + L.f0.bT * V2;            // dT/dt there (fwRatesAt's)
    const fw_real dLoss = -L.f0.lossPerH * L.f0.invCap;   // d dT/dt / d hScale
    const fw_real dCap = -dT0 * L.f0.VmCv * L.f0.invCap;  // d dT/dt / d cvScale
    const fw_real dA1 = (e->x[0] - FW_T_AMB) * dLoss, dW = dLoss + dCap;
    const fw_real lambda[2] = {dW, F5 * dW};
    if (L.frozen) {
        // Lambda = dW u (6.42): its q dt^2 Lambda Lambda^T is along u u^T, covarianceAlongU's t term
        // (t + q dt^2 dW^2 there; augNoise adds the diagonal's q dt^2): the same sum regrouped, to
        // rounding, ~5 operations a step fewer (docs/decisions.md 79).
        const fw_real r[4] = {A[0][0], A[0][1], dA1, dCap};
        covarianceAlongU(e, r, F5, dt, z.qdt2 * dW * dW);
    } else {
        const fw_real Aaug[2][4] = {{A[0][0], A[0][1], dA1, dCap}, {A[1][0], A[1][1], F5 * dA1, F5 * dCap}};
        covarianceAug(e, Aaug, dt);
    }
    augNoise(e, lambda, z.qdt2, L.frozen);
}

// (a)'s Jacobian carried between linearisations inside a zone's segment (docs/decisions.md 71):
// every step evaluates the rates at the wire's point (fwLinearize's ratesOnly: f0 exact at the
// step's start, as before), but the Jacobian columns (the chain rule through F5, B.27 and the
// closed forms' second derivatives, ~14 k cycles) only every kRelinEvery-th step; in between Aa
// and Ab move on by their drift per step between the last two linearisations (linear in time:
// they follow Z, which moves about evenly over a few steps). A zone's segment starts with two full
// linearisations (the first drift), then 3 carried steps to each full one. Measured against the host's
// filter (docs/decisions.md 71): a Jacobian carried unchanged, or by a secant through the last
// point, moved (a) 3-10x further from it; every 6th or 8th step in full, 4-20x. (b) is linearised in
// full at every step: its 4-state covariance took any carried Jacobian badly (to 0.2 mm).
const uint8_t kRelinEvery = 4;

struct Drift {
    fw_real a[2][2], b[2][2];  // d Aa, d Ab per step
    bool on;
};
Drift g_drift;

// Before the linearisation: d = d (m - 1) - A_c for a 2x2 block (m = linAge).
__attribute__((noinline)) void driftBefore(fw_real d[2][2], const fw_real Ac[2][2], fw_real mMinus1) {
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) d[i][j] = d[i][j] * mMinus1 - Ac[i][j];
}

// After it: d = (A + d) / m, by the exponent for m = 2 or 4 (the steady state: kRelinEvery), the
// same as the multiply there; no divide (docs/decisions.md 74).
__attribute__((noinline)) void driftAfter(fw_real d[2][2], const fw_real A[2][2], uint8_t m) {
    const fw_real invThird = 1.0f / 3.0f;
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) {
            fw_real v = A[i][j] + d[i][j];
            if (m == 3) v = v * invThird;
            else if (m != 1) v = m == 2 ? fwHalf(v) : fwHalf(fwHalf(v));
            d[i][j] = v;
        }
}

__attribute__((noinline)) void addDrift(fw_real m[2][2], const fw_real d[2][2]) {
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) m[i][j] += d[i][j];
}

// Whether predict may carry L's Jacobian (a moving (a) wire in the segment L was taken in, with a
// drift, fewer than kRelinEvery steps since): then L is at the wire's point with its Jacobian moved on.
__attribute__((noinline)) bool carry(FwEkf* e, Linear* L, FwHostColumn* hc) {
    if (e->form == FW_EKF_AUG || !g_drift.on || e->linAge == 0 || e->linAge >= kRelinEvery) return false;
    // Not in the reverse zone's last 30 %, where the capacity's latent part bends the rates (decision
    // 53's curvature correction): carried there, sigma left its end 0.015-0.018 MPa from the host's.
    if (e->wire.seg.status == FW_REVERSE && above(e->wire.kin.Z, 0.7f)) return false;
    if (!fwLinearize(e->wire, e->adj, 0.0f, L, hc, true)) return false;
    addDrift(L->Aa, g_drift.a);
    addDrift(L->Ab, g_drift.b);
    hc->on = false;  // the base point's column is the zone's first step's alone
    ++e->linAge;
    return true;
}

// A full linearisation, and for (a) the drift from the last one in the same segment, m = linAge
// steps ago (L's Jacobian, carried m - 1 steps with the old drift d, is A_c): d = (A - A_c + d (m -
// 1)) / m, which is (A - A_last) / m. Formed in place, d (m - 1) - A_c before, (A + d) / m after:
// no copy of A_c on the stack, whose peak is in the linearisation (RAM: docs/decisions.md 71); 3
// float operations an entry instead of 5 and no 1/m (docs/decisions.md 74).
inline __attribute__((always_inline)) void relinearize(FwEkf* e, Linear* L, FwHostColumn* hc, const Aug& a) {
    const uint8_t m = e->linAge;  // 1 .. kRelinEvery
    const bool was = m > 0 && !L->frozen && !a.on;
    if (was) {
        const fw_real mMinus1 = (fw_real)(m - 1);
        driftBefore(g_drift.a, L->Aa, mMinus1);
        driftBefore(g_drift.b, L->Ab, mMinus1);
    }
    linearizeWith(L, e->wire, a, e->adj, hc);
    g_drift.on = was && !L->frozen;
    if (g_drift.on) {
        driftAfter(g_drift.a, L->Aa, m);
        driftAfter(g_drift.b, L->Ab, m);
    }
    e->linAge = 1;
}

__attribute__((noinline)) bool predict(FwEkf* e, const StepSize& z, fw_real V0, fw_real V1) {
    const bool aug = e->form == FW_EKF_AUG;
    const Aug a = {aug, e->x[2], e->x[3]};
    static Linear L;  // static: off the frame, whose far slots cost an address adjustment each (decision 66)
    static FwHostColumn hc;
    // e->x is the wire's committed point, e->adj the adjustment fwCommit took there (the same
    // alphas and T: one evaluation of (b)'s scales a step less, decision 66).
    if (!carry(e, &L, &hc)) relinearize(e, &L, &hc, a);
    const fw_real V2 = e->lastV2;  // V0^2, as fwCommit classified the interval with it
    // A = df/dx at the posterior and V0 (3.51-3.52; 6.41), at a zone's base point with the host's
    // clamped column (fwLinearize).
    // Frozen: the T row alone (covarianceAlongU, taylorStep's frozen case), without L's zeros
    // (Ab[0][0] = Aa[0][1] = 0 there: the same numbers).
    fw_real A[2][2] = {{L.Aa[0][0], L.Ab[0][1] * V2}, {0.0f, 0.0f}};
    if (!L.frozen) {
        A[0][0] = A[0][0] + L.Ab[0][0] * V2;
        A[0][1] = L.Aa[0][1] + A[0][1];
        A[1][0] = L.Aa[1][0] + L.Ab[1][0] * V2;
        A[1][1] = L.Aa[1][1] + L.Ab[1][1] * V2;
    }
    // The mean's first (sub)step takes the same A (the same operations, so the same numbers), but
    // for a step with the host's column, which is the covariance's alone.
    const fw_real (*meanA)[2] = hc.on ? 0 : A;
    if (hc.on)
        for (uint8_t i = 0; i < 2; ++i) A[i][hc.x] = hc.a[i] + hc.b[i] * V2;
    // P first: it needs only the posterior's linearisation, which the substeps may replace.
    covariance(e, L, A, V2, z);
    fw_real y[2] = {e->x[0], e->x[1]};
    propagate(e, y, &L, z, V0, V2, V1, meanA);
    e->x[0] = y[0];
    e->x[1] = y[1];
    return fwIsFinite(y[0]) && fwIsFinite(y[1]);
}

// P_T above which ekf-aug's S takes Gamma's curvature (docs/decisions.md 80), C^2: below it the term
// is < ~4 % of r (P_T ~ 1 C^2 after a passive phase, 1e-3 to 0.1 inside a zone); the gate at 0.01
// agreed as well and cost (b) ~0.3 k cycles a step more on average.
const fw_real kCurvatureGateP_T = 5e-2f;

// Scalar measurement update (3.8-3.10): K = P H^T / S and P+ = P - K (P H^T)^T, the Joseph form
// (I - K H) P (I - K H)^T + K r K^T of the host's forms written out for the optimal gain (they are
// equal for it; this is 3 products for the 2-state form instead of 24), on the lower triangle.
__attribute__((noinline)) bool correct(FwEkf* e, fw_real z) {
    const fw_real Z = g_priorZ;  // this step's alone: a step without predict has none
    g_priorZ = NAN;
    if (!isfinite(z)) return true;  // no measurement: prediction only
    // ekf-aug with a wide P_T (the passive phase's, before a zone's first steps): Gamma's curvature
    // taken into S below; under the gate it is < ~4 % of r, not computed (no cycles in the zone steps
    // that follow; the host's ThesisEkfAug has the same gate: docs/decisions.md 80).
    fw_real H0, H1, curv = 0.0f;
    const bool wide = e->form == FW_EKF_AUG && above(e->P[0][0], kCurvatureGateP_T);
    const fw_real zPred = fwMeasurement(e->x[0], e->x[1], e->wire.seg, Z, &H0, &H1, wide ? &curv : 0);
    // H0 = dR/dT is exactly 0 where xi does not move with T (passive, nothing left): P H^T is then
    // one column of P, the same numbers without the zero products (2n + 2 float operations).
    const bool h0 = !fwIsZero(H0);
    fw_real b[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (uint8_t i = 0; i < e->n; ++i) b[i] = h0 ? e->P[i][0] * H0 + e->P[i][1] * H1 : e->P[i][1] * H1;
    fw_real S = (h0 ? H0 * b[0] + H1 * b[1] : H1 * b[1]) + FW_R;
    // + Gamma's curvature over the prior's 2-sd span of Z: Gamma's Hessian is kappa v v^T (v = grad Z,
    // kappa = (pi^2/2) curv), so 1/2 (kappa (2 sd_Z)^2)^2 = 8 (kappa v^T P v)^2 = 32 (curv g^T P g)^2
    // with g = pi/2 v (FwSegment's gT, gS); ThesisFilterModel::zoneCurvatureVariance on the host.
    if (!fwIsZero(curv)) {
        const FwSegment& g = e->wire.seg;
        const fw_real gPg = g.gT * (g.gT * e->P[0][0] + fwTwice(g.gS * e->P[0][1])) + g.gS * g.gS * e->P[1][1];
        const fw_real t = curv * gPg;
        S += (32.0f * t) * t;
    }
    if (!fwIsPositive(S) || !fwIsFinite(S)) return false;
    const fw_real invS = 1.0f / S, innov = z - zPred;
    for (uint8_t i = 0; i < e->n; ++i) {
        const fw_real K = b[i] * invS;
        e->x[i] += K * innov;
        for (uint8_t j = 0; j <= i; ++j) e->P[i][j] = e->P[j][i] = e->P[i][j] - K * b[j];
    }
    for (uint8_t i = 0; i < e->n; ++i)
        if (!fwIsPositive(e->P[i][i]) || !fwIsFinite(e->x[i])) return false;
    return true;
}

__attribute__((noinline)) bool plausible(const FwEkf* e) {  // ThesisFilterModel::plausible
#ifndef FW_REAL
    // The same test on the integer order of the bit patterns (fwOrderKey): the bounds exclude the
    // infinities and NaNs, so isfinite is implied; 8 float compares (~0.5 k cycles) a check less.
    const int32_t T = fwOrderKey(e->x[0]), S = fwOrderKey(e->x[1]);
    return T > -0x42C80000L && T < 0x447A0000L && S > -0x44FA0000L && S < 0x459C4000L;  // -100, 1000, -2000, 5000
#else
    return isfinite(e->x[0]) && isfinite(e->x[1]) && e->x[0] > -100.0f && e->x[0] < 1000.0f && e->x[1] > -2000.0f &&
           e->x[1] < 5000.0f;
#endif
}

} // namespace

void fwEkfReset(FwEkf* e, uint8_t form) {
    e->form = form;
    e->n = form == FW_EKF_AUG ? 4 : 2;
    e->started = e->diverged = false;
    fwInitialWire(&e->wire);
    e->lastZone = e->wire.seg.status;
    memset(e->x, 0, sizeof e->x);  // all-zero bits: 0.0f
    memset(e->P, 0, sizeof e->P);
    e->x[0] = e->wire.T;
    e->x[1] = e->wire.sigma;
    e->P[0][0] = FW_P0_T;
    e->P[1][1] = FW_P0_SIGMA;
    e->P[2][2] = FW_AUG_ALPHA1_SD * FW_AUG_ALPHA1_SD;
    e->P[3][3] = FW_AUG_ALPHA2_SD * FW_AUG_ALPHA2_SD;
    e->lastMs = 0;
    e->lastV = e->lastV2 = 0.0f;
    e->linAge = 0;
    e->adj = adjustOf(e);
}

namespace {
// What the E frame reports of a step (fw_onboard.cpp), kept so a failed step can put it back: the
// filter stops there (diverged) and its other fields are not read again until the next reset.
// 25 bytes of stack instead of a 170-byte copy of the filter (the stack's peak is during a step).
struct Held {
    fw_real x[4], P00, P11;
    uint8_t zone;
};

__attribute__((noinline)) void holdDiverged(FwEkf* e, const Held& h) {
    for (uint8_t i = 0; i < 4; ++i) e->x[i] = h.x[i];
    e->P[0][0] = h.P00;
    e->P[1][1] = h.P11;
    e->lastZone = h.zone;
    e->diverged = true;
}
} // namespace

void fwEkfStep(FwEkf* e, uint32_t t_ms, fw_real V, fw_real z) {
    if (e->diverged) return;  // holds the last good estimate until the next handshake
    Held before = {{e->x[0], e->x[1], e->x[2], e->x[3]}, e->P[0][0], e->P[1][1], e->lastZone};
    e->lastZone = e->wire.seg.status;
    if (e->started) {
        const int32_t dms = (int32_t)(t_ms - e->lastMs);  // wraps like the device clock
        if (dms > 0 && (!predict(e, stepSize(dms), e->lastV, V) || !plausible(e))) {
            holdDiverged(e, before);
            return;
        }
    }
    if (!correct(e, z) || !plausible(e)) {
        holdDiverged(e, before);
        return;
    }
    if (!e->started || (int32_t)(t_ms - e->lastMs) > 0) e->lastMs = t_ms;
    e->started = true;
    e->lastV = V;
    e->lastV2 = V * V;  // the next interval's V0^2: fwCommit's classification and predict's A
    if (e->form == FW_EKF_AUG) {  // ThesisEkfAug::clampExtra
        // by the bit patterns' order (above): the same for every finite x, which correct left here;
        // four float compares (~0.2 k cycles) a step less (docs/decisions.md 79)
        e->x[2] = within(e->x[2], -1e-2f, 1e-2f);
        e->x[3] = within(e->x[3], -0.9f, 2.0f);
    }
    e->adj = adjustOf(e);
    const fw_real Tj = e->wire.seg.T_j;
    fwCommit(&e->wire, e->x[0], e->x[1], e->lastV2, e->adj);
    if (!fwSame(Tj, e->wire.seg.T_j)) e->linAge = 0;  // a new segment: linearised anew (carry)
}

fw_real fwEkfDisplacement(const FwEkf* e) { return fwDisplacement(e->x[1]); }
