#include "fw_ekf_model.h"

#include <math.h>

#include "fw_params.h"

namespace {
const float kPi = 3.14159265f;
const float kMinWidth = 1e-6f;  // core's 1e-9 C, at float's resolution of thetaj
const float kInvCM = 1.0f / FW_CM;
const float kInvCA = 1.0f / FW_CA;
const float kInvDetwin = 1.0f / (FW_SIGMA_F - FW_SIGMA_S);
// The mixture rules (2.3, 2.40, 3.43) and h(T) As (2.39, 2.41) as c0 + c1 x with their constant
// products taken once here: every float operation costs ~200 cycles on the AVR.
const float kDD = FW_DM - FW_DA;
const float kRhoAL = FW_RHOA * FW_LU_OVER_A, kRhoDL = (FW_RHOM - FW_RHOA) * FW_LU_OVER_A;
const float kCap0 = FW_VM * FW_CVA * FW_CV_SCALE, kCap1 = FW_VM * (FW_CVM - FW_CVA) * FW_CV_SCALE;
const float kVmLambda = FW_VM * FW_LAMBDA;
const float kH0A = FW_H0 * FW_ASURF, kH1A = FW_H1 * FW_ASURF;

inline float clamp01(float z) { return z < 0.0f ? 0.0f : (z > 1.0f ? 1.0f : z); }

typedef FwKin Kin;

// xi'(sigma): the centred tanh of slip 3 written as the logistic 1 / (1 + e^u) (phase_kinetics.cpp).
inline float xiPrimeOf(float sigma) {
    const float Zs = (sigma - FW_SIGMA_S) * kInvDetwin;
    return 1.0f / (1.0f + expf(-2.0f * kPi * (2.0f * Zs - 1.0f)));
}

inline float zoneZ(const FwSegment& j, float T, float sigma) {
    if (j.status == FW_FORWARD) return (j.thetaj - (T - sigma * kInvCM)) * j.invWidth;  // A.2
    return ((T - sigma * kInvCA) - j.thetaj) * j.invWidth;                            // A.14 (slip 5)
}

// cos and sin of pi z on [0, 1] by two polynomials in u = z - 1/2 (cos pi z = -sin pi u,
// sin pi z = cos pi u), least squares on 2000 Chebyshev nodes in double precision (odd degree 7,
// even degree 6; docs/decisions.md): |error| <= 6e-7 for cos pi z, 7e-6 for sin pi z over the
// whole interval. 15 float operations (~2.5 k cycles) instead of avr-libc's cosf + sinf (~3.8 k).
// cos gives xi through 2.22/2.27 (6e-7 of xi is a few 1e-6 mm of stroke); sin only the
// derivatives psi (3.60-3.66), to 7e-6 of their peak.
inline void sinCosPi(float z, float* c, float* s) {
    const float u = z - 0.5f, x = u * u;
    *c = -u * (3.141581975f + x * (-5.167141302f + x * (2.541887067f + x * -0.5546088527f)));
    *s = 0.9999932489f + x * (-4.933934668f + x * (4.041248102f + x * -1.222031762f));
}

inline void trig(Kin* k) {
    if (!(k->Z > 0.0f && k->Z < 1.0f)) {  // clamped: the ends exactly
        k->c = k->Z > 0.0f ? -1.0f : 1.0f;
        k->s = 0.0f;
        return;
    }
    sinCosPi(k->Z, &k->c, &k->s);
}

void kinAt(const FwSegment& j, float T, float sigma, Kin* k) {
    k->xiP = j.status == FW_FORWARD ? xiPrimeOf(sigma) : 0.0f;
    k->Z = j.invWidth == 0.0f ? 1.0f : zoneZ(j, T, sigma);
    trig(k);
}

// k0 moved by dZ (and xi' by the factor E on e^u): the addition theorems with the small angle
// pi dZ by its series (|pi dZ| < 1e-3 here: exact to float), so a finite-difference neighbour
// costs no transcendental function. Off the open interval (0, 1) the clamped values are direct.
void kinShift(const Kin& k0, float dZ, float E, Kin* k) {
    k->Z = k0.Z + dZ;
    k->xiP = E == 1.0f || k0.xiP <= 0.0f ? k0.xiP : 1.0f / (1.0f + E * (1.0f / k0.xiP - 1.0f));
    if (!(k0.Z > 0.0f && k0.Z < 1.0f && k->Z > 0.0f && k->Z < 1.0f)) {
        trig(k);
        return;
    }
    const float u = kPi * dZ, u2 = u * u;
    const float cu = 1.0f - 0.5f * u2 * (1.0f - u2 / 12.0f), su = u * (1.0f - u2 / 6.0f);
    k->c = k0.c * cu - k0.s * su;
    k->s = k0.s * cu + k0.c * su;
}

void forward(const FwSegment& j, const Kin& k, FwFractions* f) {
    const float xiP = k.xiP;
    const float dXiP = 4.0f * kPi * xiP * (1.0f - xiP) * kInvDetwin;  // 3.62
    f->psi1 = f->psi2 = f->psi4 = 0.0f;
    if (j.invWidth == 0.0f) {  // base point at/below Mf: transformation complete (A.2)
        f->xi = 1.0f;
        f->xiS = xiP;
        f->psi3 = dXiP;
        return;
    }
    const float g = 0.5f * (1.0f - k.c);
    f->xi = j.xi_j + (1.0f - j.xi_j) * g;  // 2.22
    f->xiS = j.xiS_j + (xiP - j.xiS_j) * g;  // 2.23 / A.7
    f->psi3 = g * dXiP;
    if (!(k.Z > 0.0f && k.Z < 1.0f)) return;
    const float dg = 0.5f * kPi * k.s;
    const float dZdT = -j.invWidth, dZdS = j.invWidth * kInvCM;  // A.3 over sin phi
    f->psi1 = (1.0f - j.xi_j) * dg * dZdS;  // 3.60
    f->psi2 = (1.0f - j.xi_j) * dg * dZdT;
    f->psi3 += (xiP - j.xiS_j) * dg * dZdS;  // 3.62 (slip 4)
    f->psi4 = (xiP - j.xiS_j) * dg * dZdT;
}

void reverse(const FwSegment& j, const Kin& k, FwFractions* f) {
    f->psi1 = f->psi2 = f->psi3 = f->psi4 = 0.0f;
    if (j.invWidth == 0.0f) {  // fully austenitic
        f->xi = f->xiS = 0.0f;
        return;
    }
    const float h = 0.5f * (1.0f + k.c);
    f->xi = j.xi_j * h;  // 2.27
    f->xiS = j.xiS_j * h;  // 2.28
    if (!(k.Z > 0.0f && k.Z < 1.0f)) return;
    const float dh = -0.5f * kPi * k.s;
    const float dZdT = j.invWidth, dZdS = -j.invWidth * kInvCA;
    f->psi1 = j.xi_j * dh * dZdS;  // 3.64
    f->psi2 = j.xi_j * dh * dZdT;
    f->psi3 = j.xiS_j * dh * dZdS;  // 3.66
    f->psi4 = j.xiS_j * dh * dZdT;
}

void fractionsOf(const FwSegment& seg, const Kin& k, FwFractions* f) {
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

inline float strain(float sigma) { return FW_EPS_AT_0 + FW_EPS_SLOPE * sigma; }  // 3.21
// R_w = rho(xi) Lu (1 + eps) / A (3.43, 3.50)
inline float wireR(float xi, float eps) { return (kRhoAL + kRhoDL * xi) * (1.0f + eps); }
// h(T) As (T - T_amb), the convective loss at h scale 1 (2.39, 2.41)
inline float loss(float T) { return (kH0A + kH1A * T * T) * (T - FW_T_AMB); }
// The Joule power per V^2: R_w / (R_w + R_s)^2 (2.39); the set's R_s is a build-time constant.
inline float joulePerV2(float Rw) {
    if (FW_R_SERIES == 0.0f) return 1.0f / Rw;
    const float Rt = Rw + FW_R_SERIES;
    return Rw / (Rt * Rt);
}

float netPower(float T, float Rw, float V, const FwAdjust& a) {
    return V * V * joulePerV2(Rw) - a.hScale * loss(T);  // 2.39
}

uint8_t classify(float T, float sigma, float P) {
    const bool inRev = sigma - (T - FW_AS) * FW_CA <= 0.0f && sigma - (T - FW_AF) * FW_CA >= 0.0f;
    const bool inFwd = sigma - (T - FW_MF) * FW_CM <= 0.0f && sigma - (T - FW_MS) * FW_CM >= 0.0f;
#if FW_ZONES_OVERLAPPED
    // 6.2.1 cases 1-3 (slip 12): reverse while heating, forward while cooling.
    if (P > 0.0f && inRev) return FW_REVERSE;
    if (P < 0.0f && inFwd) return FW_FORWARD;
    return FW_PASSIVE;
#else
    // 2.7.1 picks the strip by position, 2.7.2 activates it by the sign of dT/dt.
    if (inRev) return P > 0.0f ? FW_REVERSE : FW_PASSIVE;
    if (inFwd) return P < 0.0f ? FW_FORWARD : FW_PASSIVE;
    return FW_PASSIVE;
#endif
}

void startSegment(FwSegment* s, uint8_t status, float T, float sigma, float xi, float xiS) {
    s->status = status;
    s->sigma_j = sigma;
    s->T_j = T;
    s->xi_j = xi;
    s->xiS_j = xiS;
    float width = 0.0f;
    if (status == FW_FORWARD) {
        s->thetaj = T - sigma * kInvCM;
        width = s->thetaj - FW_MF;
    } else if (status == FW_REVERSE) {
        s->thetaj = T - sigma * kInvCA;
        width = FW_AF - s->thetaj;
    } else {
        s->thetaj = 0.0f;
    }
    s->invWidth = width > kMinWidth ? 1.0f / width : 0.0f;
}

} // namespace

void fwInitialWire(FwWire* w) {
    w->T = FW_T0;
    w->sigma = FW_SIGMA0;
    w->xi = FW_XI0;
    w->xiS = FW_XIS0;
    startSegment(&w->seg, FW_PASSIVE, w->T, w->sigma, w->xi, w->xiS);
    const Kin k = {0.0f, 1.0f, 0.0f, 0.0f};
    w->kin = k;
}

void fwFractions(const FwSegment& seg, float T, float sigma, FwFractions* f) {
    Kin k = {0.0f, 1.0f, 0.0f, 0.0f};
    if (seg.status != FW_PASSIVE) kinAt(seg, T, sigma, &k);
    fractionsOf(seg, k, f);
}

namespace {
FwRatesAB ratesFrom(const FwFractions& f, float T, float sigma, const FwAdjust& a);
}

FwRatesAB fwRatesAB(float T, float sigma, const FwSegment& seg, const FwAdjust& a) {
    FwFractions f;
    fwFractions(seg, T, sigma, &f);
    return ratesFrom(f, T, sigma, a);
}

namespace {
// Column j of Aa and Ab: the forward difference of the neighbour n over step d.
void difference(FwLinear* L, uint8_t j, const FwRatesAB& n, float invD) {
    L->Aa[0][j] = (n.aT - L->f0.aT) * invD;
    L->Aa[1][j] = (n.aS - L->f0.aS) * invD;
    L->Ab[0][j] = (n.bT - L->f0.bT) * invD;
    L->Ab[1][j] = (n.bS - L->f0.bS) * invD;
}
} // namespace

void fwLinearize(const FwWire& w, const FwAdjust& a0, const FwAdjust& aT, FwLinear* L) {
    const float dT = kFwStepT, dSigma = kFwStepSigma;
    const FwSegment& seg = w.seg;
    const float T = w.T, sigma = w.sigma;
    L->T0 = T;
    L->S0 = sigma;
    FwFractions f;
    fractionsOf(seg, w.kin, &f);
    L->f0 = ratesFrom(f, T, sigma, a0);
    const FwRatesAB& r0 = L->f0;
    FwRatesAB n;  // one neighbour at a time (the stack's peak is in this call)
    if (seg.status == FW_PASSIVE) {
        // Frozen fractions (2.31-2.34), psi = 0: F5 = Theta / (1 - D deps/dsigma) and the capacity
        // do not move; T enters only the loss, sigma only R_w through the strain.
        n = r0;
        n.lossPerH = loss(T + dT);
        n.aT = -aT.hScale * n.lossPerH * r0.invCap;
        n.aS = r0.F5 * n.aT;
        difference(L, 0, n, 1.0f / dT);
        n = r0;
        n.bT = joulePerV2(wireR(f.xi, strain(sigma + dSigma))) * r0.invCap;
        n.bS = r0.F5 * n.bT;
        difference(L, 1, n, 1.0f / dSigma);
        return;
    }
    Kin k;
    const bool fwd = seg.status == FW_FORWARD;
    const float iw = seg.invWidth;
    kinShift(w.kin, (fwd ? -dT : dT) * iw, 1.0f, &k);
    fractionsOf(seg, k, &f);
    n = ratesFrom(f, T + dT, sigma, aT);
    difference(L, 0, n, 1.0f / dT);
    // e^u of xi' at sigma + dSigma: the factor exp(-4 pi dSigma / (sigma_f - sigma_s)).
    static float E = 0.0f;
    if (E == 0.0f) E = expf(-4.0f * kPi * dSigma * kInvDetwin);
    kinShift(w.kin, (fwd ? dSigma * kInvCM : -dSigma * kInvCA) * iw, fwd ? E : 1.0f, &k);
    fractionsOf(seg, k, &f);
    n = ratesFrom(f, T, sigma + dSigma, a0);
    difference(L, 1, n, 1.0f / dSigma);
}

namespace {
FwRatesAB ratesFrom(const FwFractions& f, float T, float sigma, const FwAdjust& a) {
    const float eps = strain(sigma);
    const float D = FW_DA + kDD * f.xi;  // 2.3
    FwRatesAB r;
    float cap = (kCap0 + kCap1 * f.xi) * a.cvScale;  // 2.40, 6.34
    if (f.psi1 == 0.0f && f.psi2 == 0.0f && f.psi3 == 0.0f && f.psi4 == 0.0f) {
        r.F5 = FW_THETA / (1.0f - D * FW_EPS_SLOPE);  // B.7, B.13 with the fractions frozen
    } else {
        const float g = (eps - FW_EPS_L * f.xiS) * kDD;
        const float eD = FW_EPS_L * D;
        const float Xa = 1.0f - g * f.psi1 + eD * f.psi3;  // B.7
        const float Ya = g * f.psi2 - eD * f.psi4 + FW_THETA;
        float den = Xa - D * FW_EPS_SLOPE;  // B.13 (slip 6)
        if (fabsf(den) < 1e-12f) den = den < 0.0f ? -1e-12f : 1e-12f;
        r.F5 = Ya / den;
        const float capFloor = 1e-3f * cap;
        cap -= kVmLambda * (f.psi2 + f.psi1 * r.F5);  // B.27 (slip 8)
        if (cap < capFloor) cap = capFloor;
    }
    r.VmCv = kCap0 + kCap1 * f.xi;
    r.invCap = 1.0f / cap;
    r.lossPerH = loss(T);  // 2.39
    r.aT = -a.hScale * r.lossPerH * r.invCap;
    r.bT = joulePerV2(wireR(f.xi, eps)) * r.invCap;
    r.aS = r.F5 * r.aT;
    r.bS = r.F5 * r.bT;
    return r;
}
} // namespace

float fwMeasurement(float T, float sigma, const FwSegment& seg, float* dRdT, float* dRdSigma) {
    FwFractions f;
    fwFractions(seg, T, sigma, &f);
    const float len = 1.0f + strain(sigma);
    const float rL = kRhoAL + kRhoDL * f.xi;  // rho(xi) Lu / A
    // H (3.53-3.54) from the closed forms: R = rho(xi) Lu (1 + eps) / A, xi(T, sigma).
    const float dRdXi = kRhoDL * len;
    *dRdT = dRdXi * f.psi2;
    *dRdSigma = dRdXi * f.psi1 + rL * FW_EPS_SLOPE;
    return rL * len + FW_R_SERIES;
}

void fwCommit(FwWire* w, float T, float sigma, float V, const FwAdjust& a) {
    w->T = T;
    w->sigma = sigma;
    Kin k = {0.0f, 1.0f, 0.0f, 0.0f};
    if (w->seg.status != FW_PASSIVE) kinAt(w->seg, T, sigma, &k);
    FwFractions f;
    fractionsOf(w->seg, k, &f);
    w->xi = f.xi;
    w->xiS = f.xiS;
    const float Rw = wireR(w->xi, strain(sigma));
    const uint8_t next = classify(T, sigma, netPower(T, Rw, V, a));
    // 2.7.2 (c), 6.2.1 case 3: a new segment starts here on a change and at every passive step.
    if (next != w->seg.status || next == FW_PASSIVE) {
        const bool wasForward = w->seg.status == FW_FORWARD;
        startSegment(&w->seg, next, T, sigma, w->xi, w->xiS);
        // The new segment starts at this point: Z = 0 (A.2, A.14: the base point is here), or 1
        // when nothing is left to transform; xi' is the same function of sigma in every segment.
        k.Z = next == FW_PASSIVE || w->seg.invWidth != 0.0f ? 0.0f : 1.0f;
        k.c = k.Z == 0.0f ? 1.0f : -1.0f;
        k.s = 0.0f;
        if (next != FW_FORWARD) k.xiP = 0.0f;
        else if (!wasForward) k.xiP = xiPrimeOf(sigma);
    }
    w->kin = k;
}

float fwDisplacement(float sigma) { return (sigma - FW_SIGMA0) * FW_DDELTA; }
