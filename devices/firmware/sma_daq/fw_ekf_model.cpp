#include "fw_ekf_model.h"

#include <math.h>

#include "fw_params.h"

namespace {
const fw_real kPi = 3.14159265f;
const fw_real kMinWidth = 1e-6f;  // core's 1e-9 C, at fw_real's resolution of thetaj
const fw_real kInvCM = 1.0f / FW_CM;
const fw_real kInvCA = 1.0f / FW_CA;
const fw_real kInvDetwin = 1.0f / (FW_SIGMA_F - FW_SIGMA_S);
// d xi' / d sigma = kDXiP xi' (1 - xi') (3.62); xi' = 1 / (1 + e^(kU0 + kU1 sigma)) (slip 3): the
// constant products once (docs/decisions.md 74).
const fw_real kDXiP = 4.0f * kPi * kInvDetwin;
const fw_real kU1 = -4.0f * kPi * kInvDetwin, kU0 = 2.0f * kPi * (1.0f + 2.0f * FW_SIGMA_S * kInvDetwin);
const fw_real kHalfPi = 0.5f * kPi;
// The mixture rules (2.3, 2.40, 3.43) and h(T) As (2.39, 2.41) as c0 + c1 x with their constant
// products taken once here: every fw_real operation costs ~200 cycles on the AVR.
const fw_real kDD = FW_DM - FW_DA;
const fw_real kRhoAL = FW_RHOA * FW_LU_OVER_A, kRhoDL = (FW_RHOM - FW_RHOA) * FW_LU_OVER_A;
const fw_real kCap0 = FW_VM * FW_CVA * FW_CV_SCALE, kCap1 = FW_VM * (FW_CVM - FW_CVA) * FW_CV_SCALE;
const fw_real kVmLambda = FW_VM * FW_LAMBDA;
const fw_real kH0A = FW_H0 * FW_ASURF, kH1A = FW_H1 * FW_ASURF;

inline fw_real clamp01(fw_real z) { return z < 0.0f ? 0.0f : (z > 1.0f ? 1.0f : z); }

typedef FwKin Kin;

// xi'(sigma): the centred tanh of slip 3 written as the logistic 1 / (1 + e^u) (phase_kinetics.cpp).
inline fw_real xiPrimeOf(fw_real sigma) {
    return 1.0f / (1.0f + exp(kU0 + kU1 * sigma));  // -2 pi (2 Zs - 1), Zs = (sigma - sigma_s) / detwin
}

inline fw_real zoneZ(const FwSegment& j, fw_real T, fw_real sigma) {
    if (j.status == FW_FORWARD) return (j.thetaj - (T - sigma * kInvCM)) * j.invWidth;  // A.2
    return ((T - sigma * kInvCA) - j.thetaj) * j.invWidth;                            // A.14 (slip 5)
}

// cos and sin of pi z on [0, 1] by two polynomials in u = z - 1/2 (cos pi z = -sin pi u,
// sin pi z = cos pi u), least squares on 2000 Chebyshev nodes in double precision (odd degree 7,
// even degree 6; docs/decisions.md): |error| <= 6e-7 for cos pi z, 7e-6 for sin pi z over the
// whole interval. 15 fw_real operations (~2.5 k cycles) instead of avr-libc's cosf + sinf (~3.8 k).
// cos gives xi through 2.22/2.27 (6e-7 of xi is a few 1e-6 mm of stroke); sin only the
// derivatives psi (3.60-3.66), to 7e-6 of their peak.
inline void sinCosPi(fw_real z, fw_real* c, fw_real* s) {
#ifdef FW_EXACT_TRIG  // the host's Jacobian test checks the derivation, not the polynomials
    *c = cos(kPi * z);
    *s = sin(kPi * z);
    return;
#endif
    const fw_real u = z - 0.5f, x = u * u;
    *c = -u * (3.141581975f + x * (-5.167141302f + x * (2.541887067f + x * -0.5546088527f)));
    *s = 0.9999932489f + x * (-4.933934668f + x * (4.041248102f + x * -1.222031762f));
}

inline void trig(Kin* k) {
    if (!fwInOpenUnit(k->Z)) {  // clamped: the ends exactly
        k->c = fwIsPositive(k->Z) ? -1.0f : 1.0f;
        k->s = 0.0f;
        return;
    }
    sinCosPi(k->Z, &k->c, &k->s);
}

void kinAt(const FwSegment& j, fw_real T, fw_real sigma, Kin* k) {
    k->xiP = j.status == FW_FORWARD ? xiPrimeOf(sigma) : 0.0f;
    k->Z = fwIsZero(j.invWidth) ? 1.0f : zoneZ(j, T, sigma);
    trig(k);
}

void forward(const FwSegment& j, const Kin& k, FwFractions* f) {
    const fw_real xiP = k.xiP;
    const fw_real dXiP = kDXiP * (xiP * (1.0f - xiP));  // 3.62
    f->psi1 = f->psi2 = f->psi4 = 0.0f;
    if (fwIsZero(j.invWidth)) {  // base point at/below Mf: transformation complete (A.2)
        f->xi = 1.0f;
        f->xiS = xiP;
        f->psi3 = dXiP;
        return;
    }
    const fw_real g = fwHalf(1.0f - k.c), kXi = 1.0f - j.xi_j, kS = xiP - j.xiS_j;
    f->xi = j.xi_j + kXi * g;  // 2.22
    f->xiS = j.xiS_j + kS * g;  // 2.23 / A.7
    f->psi3 = g * dXiP;
    if (!fwInOpenUnit(k.Z)) return;
    const fw_real sT = k.s * j.gT, sS = k.s * j.gS;  // dg/dZ dZ/d[T, sigma] (A.3)
    f->psi1 = kXi * sS;  // 3.60
    f->psi2 = kXi * sT;
    f->psi3 += kS * sS;  // 3.62 (slip 4)
    f->psi4 = kS * sT;
}

void reverse(const FwSegment& j, const Kin& k, FwFractions* f) {
    f->psi1 = f->psi2 = f->psi3 = f->psi4 = 0.0f;
    if (fwIsZero(j.invWidth)) {  // fully austenitic
        f->xi = f->xiS = 0.0f;
        return;
    }
    const fw_real h = fwHalf(1.0f + k.c);
    f->xi = j.xi_j * h;  // 2.27
    f->xiS = j.xiS_j * h;  // 2.28
    if (!fwInOpenUnit(k.Z)) return;
    const fw_real sT = -(k.s * j.gT), sS = -(k.s * j.gS);  // dh/dZ dZ/d[T, sigma], dh/dZ = -pi/2 sin pi Z
    f->psi1 = j.xi_j * sS;  // 3.64
    f->psi2 = j.xi_j * sT;
    f->psi3 = j.xiS_j * sS;  // 3.66
    f->psi4 = j.xiS_j * sT;
}

__attribute__((noinline)) void fractionsOf(const FwSegment& seg, const Kin& k, FwFractions* f) {
    if (seg.status == FW_FORWARD) {
        forward(seg, k, f);
    } else if (seg.status == FW_REVERSE) {
        reverse(seg, k, f);
    } else {  // 2.31-2.34
        f->xi = seg.xi_j;
        f->xiS = seg.xiS_j;
        f->psi1 = f->psi2 = f->psi3 = f->psi4 = 0.0f;
    }
}

// fractionsOf for fwCommit: a passive segment's fractions are its memory (2.31-2.34) without the
// call, whose prologue saves the registers the zones' forms need (~0.2 k cycles a call, two calls a
// passive step; docs/decisions.md 66).
__attribute__((noinline)) void commitFractions(const FwSegment& seg, const Kin& k, FwFractions* f) {
    if (seg.status != FW_PASSIVE) return fractionsOf(seg, k, f);
    f->xi = seg.xi_j;
    f->xiS = seg.xiS_j;
    f->psi1 = f->psi2 = f->psi3 = f->psi4 = 0.0f;
}

inline fw_real strain(fw_real sigma) { return FW_EPS_AT_0 + FW_EPS_SLOPE * sigma; }  // 3.21
// h(T) As (T - T_amb), the convective loss at h scale 1 (2.39, 2.41), and its d/dT
// h(T) As + 2 h1 As T (T - T_amb): 4 multiplies for both instead of 6 (docs/decisions.md 66).
inline fw_real loss(fw_real T, fw_real* dLossDT) {
    const fw_real h1T = kH1A * T, hA = kH0A + h1T * T, dT = T - FW_T_AMB;
    *dLossDT = hA + fwTwice(h1T) * dT;
    return hA * dT;
}
// rho(xi) Lu / A (3.43) for the last xi asked: a passive wire keeps its xi, so its fwCommit and
// measurement take it from here (the same number; docs/decisions.md 66).
struct RhoL {
    fw_real xi, rL;
};
RhoL g_rhoL = {-1.0f, 0.0f};  // xi = -1: none yet
inline fw_real rhoL(fw_real xi) {
    if (!fwSame(xi, g_rhoL.xi)) {
        g_rhoL.xi = xi;
        g_rhoL.rL = kRhoAL + kRhoDL * xi;
    }
    return g_rhoL.rL;
}
// The Joule power per V^2, R_w / (R_w + R_s)^2 (2.39; the set's R_s is a build-time constant), and its d/dR_w, (R_s - R_w) / (R_w + R_s)^3, with one divide.
inline fw_real joulePerV2(fw_real Rw, fw_real* dJdR) {
    if (FW_R_SERIES == 0.0f) {
        const fw_real j = 1.0f / Rw;
        *dJdR = -j * j;
        return j;
    }
    const fw_real invRt = 1.0f / (Rw + FW_R_SERIES), invRt2 = invRt * invRt;
    *dJdR = (FW_R_SERIES - Rw) * invRt2 * invRt;
    return Rw * invRt2;
}


// d <= c for a constant c (on the board by the bit patterns' integer order, fwOrderKey).
inline bool notAbove(fw_real d, fw_real c) {
#ifndef FW_REAL
    return fwOrderKey(d) <= fwOrderKey(c);
#else
    return d <= c;
#endif
}
// Whether (T, sigma) is in the reverse (forward) strip: sigma - C (T - T_edge) between 0 at both
// edges (2.7.1), as d = sigma - C T against the constants -C T_edge. Functions, so classify
// evaluates a strip only where its answer is read; each is 1 multiply and 1 subtract (was 2 and 4:
// ~0.4 k cycles a step less; docs/decisions.md 66).
inline bool inReverseStrip(fw_real T, fw_real sigma) {
    const fw_real d = sigma - FW_CA * T;
    return notAbove(d, -FW_CA * FW_AS) && notAbove(-FW_CA * FW_AF, d);
}
inline bool inForwardStrip(fw_real T, fw_real sigma) {
    const fw_real d = sigma - FW_CM * T;
    return notAbove(d, -FW_CM * FW_MF) && notAbove(-FW_CM * FW_MS, d);
}

uint8_t classify(fw_real T, fw_real sigma, fw_real P) {
#if FW_ZONES_OVERLAPPED
    // 6.2.1 cases 1-3 (slip 12): reverse while heating, forward while cooling.
    if (fwIsPositive(P) && inReverseStrip(T, sigma)) return FW_REVERSE;
    if (fwIsNegative(P) && inForwardStrip(T, sigma)) return FW_FORWARD;
    return FW_PASSIVE;
#else
    // 2.7.1 picks the strip by position, 2.7.2 activates it by the sign of dT/dt.
    if (inReverseStrip(T, sigma)) return fwIsPositive(P) ? FW_REVERSE : FW_PASSIVE;
    if (inForwardStrip(T, sigma)) return fwIsNegative(P) ? FW_FORWARD : FW_PASSIVE;
    return FW_PASSIVE;
#endif
}

void startSegment(FwSegment* s, uint8_t status, fw_real T, fw_real sigma, fw_real xi, fw_real xiS) {
    s->status = status;
    s->T_j = T;
    s->xi_j = xi;
    s->xiS_j = xiS;
    fw_real width = 0.0f;
    if (status == FW_FORWARD) {
        s->thetaj = T - sigma * kInvCM;
        width = s->thetaj - FW_MF;
    } else if (status == FW_REVERSE) {
        s->thetaj = T - sigma * kInvCA;
        width = FW_AF - s->thetaj;
    } else {
        s->thetaj = s->invWidth = 0.0f;  // passive: no compare (~60 cycles at every passive step)
        return;
    }
    s->invWidth = width > kMinWidth ? 1.0f / width : 0.0f;
    const fw_real g = kHalfPi * s->invWidth;  // pi/2 dZ/dT (A.3, A.14), dZ/dsigma = -dZ/dT / C
    s->gT = status == FW_FORWARD ? -g : g;
    s->gS = status == FW_FORWARD ? g * kInvCM : -(g * kInvCA);
}

} // namespace

void fwElectrics(fw_real T, fw_real sigma, fw_real xi, FwElectrics* el) {
    el->eps = strain(sigma);
    el->rL = rhoL(xi);                                                  // rho(xi) Lu / A (3.43)
    el->jPerV2 = joulePerV2(el->rL * (1.0f + el->eps), &el->dJdR);  // R_w = rL (1 + eps) (3.50)
    el->lossPerH = loss(T, &el->dLossDT);                              // 2.39, 2.41
}

void fwInitialWire(FwWire* w) {
    w->T = FW_T0;
    w->sigma = FW_SIGMA0;
    w->xi = FW_XI0;
    w->xiS = FW_XIS0;
    startSegment(&w->seg, FW_PASSIVE, w->T, w->sigma, w->xi, w->xiS);
    const Kin k = {0.0f, 1.0f, 0.0f, 0.0f};
    w->kin = k;
    w->psi1 = w->psi2 = w->psi3 = w->psi4 = 0.0f;  // passive: frozen
    fwElectrics(w->T, w->sigma, w->xi, &w->el);
}

void fwFractions(const FwSegment& seg, fw_real T, fw_real sigma, FwFractions* f) {
    Kin k = {0.0f, 1.0f, 0.0f, 0.0f};
    if (seg.status != FW_PASSIVE) kinAt(seg, T, sigma, &k);
    fractionsOf(seg, k, f);
}

namespace {
// What the Jacobian (column) reuses of the rates' evaluation (ratesFrom).
struct Mid {
    fw_real eps, D, G, eD, invDen, rL, dJdR, dLossDT;
    bool frozen, floored;
};

// ratesFrom's F5 and 1/cap with the fractions frozen, for the xi and Cv scale they were taken at.
struct Frozen {
    fw_real xi, cvScale, F5, VmCv, invCap;
};
Frozen g_frozen = {-1.0f, -1.0f, 0.0f, 0.0f, 0.0f};  // xi = -1: none yet

// el: the electrics at (T, sigma, f.xi).
// moving: the fractions' derivatives move with the state (secondDerivatives), so a point with
// psi = 0 is not frozen for the Jacobian.
// tRowOnly: a frozen point's aS, bS are not formed (fwLinearize's frozen L, FwLinear).
FwRatesAB ratesFrom(const FwFractions& f, const FwElectrics& el, const FwAdjust& a, Mid* m, bool moving,
                    bool tRowOnly) {
    m->eps = el.eps;
    FwRatesAB r;
    m->frozen = !moving && fwIsZero(f.psi1) && fwIsZero(f.psi2) && fwIsZero(f.psi3) && fwIsZero(f.psi4);
    m->floored = false;
    if (m->frozen) {
        m->D = m->G = m->eD = m->invDen = 0.0f;  // not read: column() takes frozenColumn()
        // F5, Vm Cv (2.3, 2.40) and 1/cap depend on xi (and the Cv scale) alone here, and a passive
        // wire keeps its xi from step to step: two divides and ~5 operations a step kept, the same
        // numbers.
        if (!fwSame(f.xi, g_frozen.xi)) {
            g_frozen.xi = f.xi;
            g_frozen.F5 = FW_THETA / (1.0f - (FW_DA + kDD * f.xi) * FW_EPS_SLOPE);  // B.7, B.13 frozen
            g_frozen.VmCv = kCap0 + kCap1 * f.xi;
            g_frozen.cvScale = -1.0f;
        }
        r.VmCv = g_frozen.VmCv;
        if (!fwSame(a.cvScale, g_frozen.cvScale)) {
            g_frozen.cvScale = a.cvScale;
            g_frozen.invCap = 1.0f / (a.unit ? r.VmCv : r.VmCv * a.cvScale);  // 6.34
        }
        r.F5 = g_frozen.F5;
        r.invCap = g_frozen.invCap;
    } else {
        m->D = FW_DA + kDD * f.xi;  // 2.3
        r.VmCv = kCap0 + kCap1 * f.xi;  // 2.40
        fw_real cap = a.unit ? r.VmCv : r.VmCv * a.cvScale;  // 6.34
        m->G = (m->eps - FW_EPS_L * f.xiS) * kDD;
        m->eD = FW_EPS_L * m->D;
        const fw_real Xa = 1.0f - m->G * f.psi1 + m->eD * f.psi3;  // B.7
        const fw_real Ya = m->G * f.psi2 - m->eD * f.psi4 + FW_THETA;
        fw_real den = Xa - m->D * FW_EPS_SLOPE;  // B.13 (slip 6)
        if (fabs(den) < 1e-12f) den = den < 0.0f ? -1e-12f : 1e-12f;
        m->invDen = 1.0f / den;
        r.F5 = Ya * m->invDen;
        const fw_real capFloor = 1e-3f * cap;
        cap -= kVmLambda * (f.psi2 + f.psi1 * r.F5);  // B.27 (slip 8)
        if (cap < capFloor) {
            cap = capFloor;
            m->floored = true;
        }
        r.invCap = 1.0f / cap;
    }
    // d cap / d cvScale: Vm Cv, or the floor's 1e-3 Vm Cv where B.27's capacity is floored (the
    // floor scales with Cv, sma_model.cpp), as the host's forward difference in alpha2 sees it.
    if (m->floored) r.VmCv *= 1e-3f;
    r.lossPerH = el.lossPerH;  // 2.39
    r.aT = -(a.unit ? r.lossPerH : a.hScale * r.lossPerH) * r.invCap;
    m->rL = el.rL;  // R_w = rL (1 + eps) (3.43, 3.50)
    m->dJdR = el.dJdR;
    r.bT = el.jPerV2 * r.invCap;
    if (m->frozen && tRowOnly) {  // fwLinearize's frozen L: the sigma row is F5 times the T row
        r.aS = r.bS = 0.0f;
        return r;
    }
    r.aS = r.F5 * r.aT;
    r.bS = r.F5 * r.bT;
    return r;
}

// The closed forms' second derivatives d psi_k / d [T, sigma] for the segment (of 3.60-3.66; psi1 =
// dxi/dsigma, psi2 = dxi/dT, psi3 = dxiS/dsigma, psi4 = dxiS/dT). Both zones are xi = xi_j + kXi g,
// xiS = xiS_j + kS g with g = (1 - cos pi Z) / 2 (2.22-2.23; 2.27-2.28 with kXi = -xi_j,
// kS = -xiS_j) and Z linear in (T, sigma) (A.2, A.14); in the forward zone kS holds xi'(sigma) (slip 3),
// the logistic whose derivative is dXiP (3.62) and second derivative dXiP 4 pi (1 - 2 xi') / width.
struct FracD {
    fw_real p[4][2];
};

// At a segment's base point (Z = 0 exactly, where fwCommit starts it) g is clamped on one side; these
// are the strip's side, where the wire goes (Z grows over the zone's first step): without them the
// first step's mean would miss how F5 and the capacity start to move (docs/decisions.md 46).
// Returns whether any entry is non-zero.
bool secondDerivatives(const FwSegment& j, const Kin& k, FracD* d) {
    for (uint8_t i = 0; i < 4; ++i) d->p[i][0] = d->p[i][1] = 0.0f;
    if (j.status == FW_PASSIVE) return false;  // 2.31-2.34: frozen
    const bool fwd = j.status == FW_FORWARD;
    fw_real dXiP = 0.0f;
    if (fwd) {
        const fw_real xiP = k.xiP;
        dXiP = kDXiP * (xiP * (1.0f - xiP));  // d xi' / d sigma (3.62)
        const fw_real ddXiP = kDXiP * dXiP * (1.0f - fwTwice(xiP));
        const fw_real g = fwIsZero(j.invWidth) ? 1.0f : fwHalf(1.0f - k.c);
        d->p[2][1] = g * ddXiP;  // psi3 = g dXiP + ...
    }
    if (fwIsZero(j.invWidth) || !fwInUnit(k.Z)) return !fwIsZero(d->p[2][1]);  // g clamped: no dg
    const fw_real dg = 0.5f * kPi * k.s, ddg = 0.5f * kPi * kPi * k.c;  // dg/dZ, d2g/dZ2
    const fw_real zT = fwd ? -j.invWidth : j.invWidth;                // A.3
    const fw_real zS = fwd ? j.invWidth * kInvCM : -j.invWidth * kInvCA;
    const fw_real kXi = fwd ? 1.0f - j.xi_j : -j.xi_j;
    const fw_real kS = fwd ? k.xiP - j.xiS_j : -j.xiS_j;
    const fw_real uT = ddg * zT, uTT = uT * zT, uTS = uT * zS, uSS = ddg * zS * zS;
    d->p[0][0] = kXi * uTS;  // psi1 = kXi dg zS
    d->p[0][1] = kXi * uSS;
    d->p[1][0] = kXi * uTT;  // psi2 = kXi dg zT
    d->p[1][1] = kXi * uTS;
    d->p[2][0] = kS * uTS;  // psi3 = g dXiP + kS dg zS
    d->p[2][1] += kS * uSS;
    d->p[3][0] = kS * uTT;  // psi4 = kS dg zT
    d->p[3][1] = kS * uTS;
    if (fwd) {  // d kS / d sigma = dXiP
        const fw_real gpT = dXiP * dg * zT, gpS = dXiP * dg * zS;
        d->p[2][0] += gpT;
        d->p[2][1] += 2.0f * gpS;
        d->p[3][1] += gpT;
    }
    return true;
}

// d/dT of the loss times the h scale: hScale dLoss/dT + dH loss (ekf-aug's alpha1 in dH, 6.33);
// dLoss/dT alone with unit scales (ekf-explicit: dH = 0), the same number for 3 fewer operations.
inline fw_real lossSlope(const Mid& m, const FwRatesAB& r, const FwAdjust& a, fw_real dH) {
    return a.unit ? m.dLossDT : a.hScale * m.dLossDT + dH * r.lossPerH;
}

// column() with the fractions frozen (psi = 0: passive, or nothing left to transform): the capacity
// and F5 do not move, so d/dT is the loss's alone and d/dsigma R_w's through the strain (3.21). The
// terms column() would add are exact zeros: the same numbers for ~35 fewer float operations a step.
// The sigma rows, F5 times these, are not formed (FwLinear; docs/decisions.md 66).
void frozenColumn(FwLinear* L, uint8_t x, const Mid& m, const FwAdjust& a, fw_real dH) {
    const FwRatesAB& r = L->f0;
    fw_real daT = 0.0f, dbT = 0.0f;
    if (x == 0) daT = -lossSlope(m, r, a, dH) * r.invCap;
    else dbT = m.dJdR * (m.rL * FW_EPS_SLOPE) * r.invCap;
    L->Aa[0][x] = daT;
    L->Ab[0][x] = dbT;
    L->Aa[1][x] = L->Ab[1][x] = 0.0f;
}

// Column x (0: T, 1: sigma) of Aa and Ab: ratesFrom's chain rule, F5 = Ya / den (B.7, B.13), the
// capacity of B.27, the loss h(T) As (T - T_amb) (2.39, 2.41), R_w = rL (1 + eps) (3.43, 3.21).
void column(FwLinear* L, uint8_t x, const FwFractions& f, const FracD& d, const Mid& m, const FwAdjust& a,
            fw_real dH) {
    const FwRatesAB& r = L->f0;
    if (m.frozen) {  // psi = 0: the capacity and F5 are constant, the same values without the zero terms
        frozenColumn(L, x, m, a, dH);
        return;
    }
    const fw_real dXi = x == 0 ? f.psi2 : f.psi1, dEps = x == 0 ? 0.0f : FW_EPS_SLOPE;
    const fw_real dCap0 = a.unit ? kCap1 * dXi : kCap1 * dXi * a.cvScale;  // 2.40
    fw_real dF5 = 0.0f, dCap = dCap0;               // frozen: psi = 0 here and around
    if (!m.frozen) {
        const fw_real dXiS = x == 0 ? f.psi4 : f.psi3;
        const fw_real dD = kDD * dXi;  // 2.3
        const fw_real dG = (dEps - FW_EPS_L * dXiS) * kDD, deD = FW_EPS_L * dD;
        const fw_real dXa = m.eD * d.p[2][x] + deD * f.psi3 - dG * f.psi1 - m.G * d.p[0][x];
        const fw_real dYa = dG * f.psi2 + m.G * d.p[1][x] - deD * f.psi4 - m.eD * d.p[3][x];
        dF5 = (dYa - r.F5 * (dXa - dD * FW_EPS_SLOPE)) * m.invDen;
        dCap = m.floored ? 1e-3f * dCap0 : dCap0 - kVmLambda * (d.p[1][x] + d.p[0][x] * r.F5 + f.psi1 * dF5);
    }
    const fw_real dCapRel = dCap * r.invCap;  // d(1/cap) = -dCap / cap^2
    const fw_real dLoss = x == 0 ? lossSlope(m, r, a, dH) : 0.0f;
    const fw_real daT = -dLoss * r.invCap - r.aT * dCapRel;
    const fw_real dRw = kRhoDL * dXi * (1.0f + m.eps) + m.rL * dEps;
    const fw_real dbT = m.dJdR * dRw * r.invCap - r.bT * dCapRel;
    L->Aa[0][x] = daT;
    L->Ab[0][x] = dbT;
    L->Aa[1][x] = dF5 * r.aT + r.F5 * daT;  // dsigma/dt = F5 dT/dt
    L->Ab[1][x] = dF5 * r.bT + r.F5 * dbT;
}
} // namespace

FwRatesAB fwRatesAB(fw_real T, fw_real sigma, const FwSegment& seg, const FwAdjust& a) {
    FwFractions f;
    fwFractions(seg, T, sigma, &f);
    FwElectrics el;
    fwElectrics(T, sigma, f.xi, &el);
    Mid m;
    return ratesFrom(f, el, a, &m, false, false);
}

// One evaluation of the rates at the wire's point and their Jacobian from its intermediates.
bool fwLinearize(const FwWire& w, const FwAdjust& a, fw_real dHScaleDT, FwLinear* L, FwHostColumn* hc, bool ratesOnly) {
    L->T0 = w.T;
    L->S0 = w.sigma;
    const FwFractions f = {w.xi, w.xiS, w.psi1, w.psi2, w.psi3, w.psi4};  // fwCommit's
    static FracD d;  // static, as Mid: off the frame, whose far slots cost an address adjustment each (decision 66)
    static Mid m;
    if (ratesOnly) {  // psi != 0 here: the sigma rows are formed, and L stays a moving one
        L->f0 = ratesFrom(f, w.el, a, &m, false, true);
        return !m.frozen;
    }
    const bool moving = secondDerivatives(w.seg, w.kin, &d);
    L->f0 = ratesFrom(f, w.el, a, &m, moving, true);  // fwCommit's electrics at this point
    L->frozen = m.frozen;
    m.dLossDT = w.el.dLossDT;  // d/dT of (h0 + h1 T^2) As (T - T_amb), fwCommit's
    column(L, 0, f, d, m, a, dHScaleDT);
    column(L, 1, f, d, m, a, 0.0f);
    if (!hc) return false;
    hc->on = moving && fwIsZero(w.kin.Z) && !fwIsZero(w.seg.invWidth);
    if (!hc->on) return false;
    // The base point: the host's + step in T (forward: cooling moves Z up) or in sigma (reverse)
    // leaves the strip, where g is clamped: that column without the second derivatives.
    const uint8_t x = w.seg.status == FW_FORWARD ? 0 : 1;
    const fw_real keep[4] = {L->Aa[0][x], L->Aa[1][x], L->Ab[0][x], L->Ab[1][x]};
    for (uint8_t i = 0; i < 4; ++i) d.p[i][x] = 0.0f;
    column(L, x, f, d, m, a, x == 0 ? dHScaleDT : 0.0f);
    hc->x = x;
    hc->a[0] = L->Aa[0][x];
    hc->a[1] = L->Aa[1][x];
    hc->b[0] = L->Ab[0][x];
    hc->b[1] = L->Ab[1][x];
    L->Aa[0][x] = keep[0];
    L->Aa[1][x] = keep[1];
    L->Ab[0][x] = keep[2];
    L->Ab[1][x] = keep[3];
    return false;
}

void fwStartSegment(FwSegment* s, uint8_t status, fw_real T, fw_real sigma, fw_real xi, fw_real xiS) {
    startSegment(s, status, T, sigma, xi, xiS);
}

FwKin fwKinAt(const FwSegment& seg, fw_real T, fw_real sigma) {
    Kin k = {0.0f, 1.0f, 0.0f, 0.0f};
    if (seg.status != FW_PASSIVE) kinAt(seg, T, sigma, &k);
    return k;
}

namespace {
// xi and its derivatives psi1 = dxi/dsigma, psi2 = dxi/dT alone, as forward()/reverse() compute them:
// Gamma depends on the fractions only through xi (3.50), so the measurement needs neither xi'(sigma)
// (an expf) nor xiS and its derivatives.
// bend (when given): the closed form's d2xi/dZ2 over pi^2/2 inside the zone (kXi cos pi Z), else 0.
fw_real xiOnly(const FwSegment& j, fw_real T, fw_real sigma, fw_real Zknown, fw_real* psi1, fw_real* psi2,
               fw_real* bend) {
    *psi1 = *psi2 = 0.0f;
    if (bend) *bend = 0.0f;
    if (j.status == FW_PASSIVE) return j.xi_j;  // 2.31
    const bool fwd = j.status == FW_FORWARD;
    if (fwIsZero(j.invWidth)) return fwd ? 1.0f : 0.0f;
    Kin k;
    k.Z = fwIsFinite(Zknown) ? Zknown : zoneZ(j, T, sigma);
    trig(&k);
    const bool inside = fwInOpenUnit(k.Z);
    if (fwd) {
        const fw_real g = fwHalf(1.0f - k.c), kXi = 1.0f - j.xi_j;
        if (inside) {
            *psi1 = kXi * (k.s * j.gS);  // 3.60
            *psi2 = kXi * (k.s * j.gT);
            if (bend) *bend = kXi * k.c;
        }
        return j.xi_j + kXi * g;  // 2.22
    }
    if (inside) {
        *psi1 = -(j.xi_j * (k.s * j.gS));  // 3.64
        *psi2 = -(j.xi_j * (k.s * j.gT));
        if (bend) *bend = -(j.xi_j * k.c);
    }
    return j.xi_j * fwHalf(1.0f + k.c);  // 2.27
}
} // namespace

namespace {
// Gamma of a frozen xi (psi1 = psi2 = 0: passive, or outside the zone's strip): R = rL (1 + eps0) +
// R_s + rL eps' sigma, affine in sigma with H = [0, rL eps'] (3.21, 3.50, 3.53-3.54): its two
// constants kept for the xi they were taken at, so a passive step's measurement is one multiply and
// one add (~1 k cycles less; the same R to float rounding: docs/decisions.md 66).
struct FrozenGamma {
    fw_real xi, R0, H1;
};
FrozenGamma g_gamma = {-1.0f, 0.0f, 0.0f};  // xi = -1: none yet
}  // namespace

fw_real fwMeasurement(fw_real T, fw_real sigma, const FwSegment& seg, fw_real Z, fw_real* dRdT, fw_real* dRdSigma,
                      fw_real* curv) {
    fw_real psi1, psi2, bend = 0.0f;
    const fw_real xi = xiOnly(seg, T, sigma, Z, &psi1, &psi2, curv ? &bend : 0);
    if (curv) *curv = 0.0f;
    if (fwIsZero(psi1) && fwIsZero(psi2)) {
        if (!fwSame(xi, g_gamma.xi)) {
            const fw_real rL = rhoL(xi);
            g_gamma.xi = xi;
            g_gamma.R0 = rL * (1.0f + FW_EPS_AT_0) + FW_R_SERIES;
            g_gamma.H1 = rL * FW_EPS_SLOPE;
        }
        *dRdT = 0.0f;
        *dRdSigma = g_gamma.H1;
        return g_gamma.R0 + g_gamma.H1 * sigma;
    }
    const fw_real len = (1.0f + FW_EPS_AT_0) + FW_EPS_SLOPE * sigma;  // 1 + eps (3.21), the constant folded
    const fw_real rL = rhoL(xi);  // rho(xi) Lu / A
    // H (3.53-3.54) from the closed forms: R = rho(xi) Lu (1 + eps) / A, xi(T, sigma).
    const fw_real dRdXi = kRhoDL * len;
    *dRdT = dRdXi * psi2;
    *dRdSigma = dRdXi * psi1 + rL * FW_EPS_SLOPE;
    if (curv) *curv = dRdXi * bend;
    return rL * len + FW_R_SERIES;
}

void fwCommit(FwWire* w, fw_real T, fw_real sigma, fw_real V2, const FwAdjust& a) {
    w->T = T;
    w->sigma = sigma;
    Kin k = {0.0f, 1.0f, 0.0f, 0.0f};
    if (w->seg.status != FW_PASSIVE) kinAt(w->seg, T, sigma, &k);
    FwFractions f;
    commitFractions(w->seg, k, &f);
    w->xi = f.xi;
    w->xiS = f.xiS;
    fwElectrics(T, sigma, w->xi, &w->el);
    const fw_real loss = a.unit ? w->el.lossPerH : a.hScale * w->el.lossPerH;
    const uint8_t next = classify(T, sigma, V2 * w->el.jPerV2 - loss);  // 2.39
    // 2.7.2 (c), 6.2.1 case 3: a new segment starts here on a change and at every passive step.
    if (next != w->seg.status || next == FW_PASSIVE) {
        const bool wasForward = w->seg.status == FW_FORWARD;
        startSegment(&w->seg, next, T, sigma, w->xi, w->xiS);
        // The new segment starts at this point: Z = 0 (A.2, A.14: the base point is here), or 1
        // when nothing is left to transform; xi' is the same function of sigma in every segment.
        const bool base = next == FW_PASSIVE || !fwIsZero(w->seg.invWidth);
        k.Z = base ? 0.0f : 1.0f;
        k.c = base ? 1.0f : -1.0f;
        k.s = 0.0f;
        if (next != FW_FORWARD) k.xiP = 0.0f;
        else if (!wasForward) k.xiP = xiPrimeOf(sigma);
        // The new segment's fractions at its base point: xi, xiS unchanged, but for a segment with
        // nothing left to transform (xi = 1 forward, 0 reverse), which the linearisation must see.
        commitFractions(w->seg, k, &f);
        if (!fwSame(f.xi, w->xi)) fwElectrics(T, sigma, f.xi, &w->el);  // R_w moves with xi
        w->xi = f.xi;
        w->xiS = f.xiS;
    }
    w->kin = k;
    w->psi1 = f.psi1;
    w->psi2 = f.psi2;
    w->psi3 = f.psi3;
    w->psi4 = f.psi4;
}

fw_real fwZoneZ(const FwSegment& seg, fw_real T, fw_real sigma) { return zoneZ(seg, T, sigma); }

fw_real fwDisplacement(fw_real sigma) { return (sigma - FW_SIGMA0) * FW_DDELTA; }
