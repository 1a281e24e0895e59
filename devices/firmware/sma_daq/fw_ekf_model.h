#pragma once
// The wire model of the thesis filters in single precision, for the on-board EKFs (fw_ekf.h):
// the compact port of core/model (sma_model, phase_kinetics, phase_diagram, heat_transfer) and
// core/estimators/thesis_filter_model for what the chapter 7 rig uses: the linear spring
// (3.21-3.22), the mixture resistivity (3.43) and h = h0 + h1 T^2 (2.41). The constants come from
// fw_params.h, generated at build time from the host's parameter set (sma_fw_paramgen).
// Plain C++11 for avr-gcc 5.4: no STL, no heap.
#include <stdint.h>

// float on the AVR (whose double is the same 32-bit float, so exp and fabs are the float functions
// there); the host's Jacobian test builds this model with FW_REAL=double (tests/devices/fw_host).
#ifdef FW_REAL
typedef FW_REAL fw_real;
#else
typedef float fw_real;
#endif

// Float tests by the bit pattern in single precision (the board, and its host build in the
// agreement test): on the AVR a float compare is a ~60-cycle call to avr-libc (__cmpsf2, ~28 a step;
// docs/decisions.md 60). The same answers for every non-NaN value, -0 included; with FW_REAL=double
// (the Jacobian test) the plain compares.
#ifndef FW_REAL
#include <string.h>
inline int32_t fwBits(fw_real v) {
    int32_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}
inline bool fwIsZero(fw_real v) { return (fwBits(v) & 0x7FFFFFFFL) == 0; }  // +0 or -0
inline bool fwSame(fw_real a, fw_real b) { return fwBits(a) == fwBits(b); }  // a cache's key: -0 != +0
// 0 < z < 1 (NaN: false) and 0 <= z < 1
inline bool fwInOpenUnit(fw_real z) {
    const int32_t b = fwBits(z);
    return b > 0 && b < 0x3F800000L;
}
inline bool fwInUnit(fw_real z) {
    const int32_t b = fwBits(z);
    return (b >= 0 && b < 0x3F800000L) || b == (int32_t)0x80000000L;
}
inline bool fwIsPositive(fw_real v) { return fwBits(v) > 0 && fwBits(v) <= 0x7F800000L; }  // v > 0, +inf too
inline bool fwIsFinite(fw_real v) { return (fwBits(v) & 0x7F800000L) != 0x7F800000L; }
inline bool fwIsNegative(fw_real v) {  // v < 0, -inf too
    const int32_t b = fwBits(v);
    return b < 0 && b != (int32_t)0x80000000L && (uint32_t)b <= 0xFF800000UL;
}
inline bool fwIsNotPositive(fw_real v) {  // v <= 0
    const int32_t b = fwBits(v);
    return b == 0 || (b < 0 && (uint32_t)b <= 0xFF800000UL);
}
inline bool fwIsNotNegative(fw_real v) {  // v >= 0
    const int32_t b = fwBits(v);
    return (b >= 0 && b <= 0x7F800000L) || b == (int32_t)0x80000000L;
}
// A key that orders the floats as the integers (-0 as +0; a NaN beyond the infinities of its sign).
inline int32_t fwOrderKey(fw_real v) {
    const int32_t b = fwBits(v);
    return b < 0 ? -(b & 0x7FFFFFFFL) : b;
}
// x / 2 and 2 x on the exponent field: the float multiply's result exactly where x and the result
// are normal, else that multiply; ~15 cycles instead of ~100 for a multiply by 0.5 or 2.
__attribute__((noinline)) inline fw_real fwHalf(fw_real x) {
    const uint32_t e = (uint32_t)fwBits(x) & 0x7F800000UL;
    if (e < 0x01000000UL || e == 0x7F800000UL) return x * 0.5f;
    const uint32_t b = (uint32_t)fwBits(x) - 0x00800000UL;
    memcpy(&x, &b, sizeof x);
    return x;
}
__attribute__((noinline)) inline fw_real fwTwice(fw_real x) {
    const uint32_t e = (uint32_t)fwBits(x) & 0x7F800000UL;
    if (e == 0 || e >= 0x7F000000UL) return x * 2.0f;
    const uint32_t b = (uint32_t)fwBits(x) + 0x00800000UL;
    memcpy(&x, &b, sizeof x);
    return x;
}
#else
inline fw_real fwHalf(fw_real x) { return x * 0.5f; }
inline fw_real fwTwice(fw_real x) { return x * 2.0f; }
inline bool fwIsZero(fw_real v) { return v == 0; }
inline bool fwSame(fw_real a, fw_real b) { return a == b; }
inline bool fwInOpenUnit(fw_real z) { return z > 0 && z < 1; }
inline bool fwInUnit(fw_real z) { return z >= 0 && z < 1; }
inline bool fwIsPositive(fw_real v) { return v > 0; }
inline bool fwIsFinite(fw_real v) { return v - v == 0; }
inline bool fwIsNegative(fw_real v) { return v < 0; }
inline bool fwIsNotPositive(fw_real v) { return v <= 0; }
inline bool fwIsNotNegative(fw_real v) { return v >= 0; }
#endif

enum FwZone : uint8_t { FW_PASSIVE = 0, FW_REVERSE = 1, FW_FORWARD = 2 };

// The segment memory (2.6.2.2) with the per-segment constants of the closed forms cached, so a
// rate evaluation does not divide by the segment's width again.
// gT, gS: pi/2 dZ/dT and pi/2 dZ/dsigma (A.3), the per-segment factors of every psi (3.60-3.66):
// psi = k (sin pi Z) g, one multiply where it was three (docs/decisions.md 74).
struct FwSegment {
    uint8_t status;
    fw_real T_j, xi_j, xiS_j;
    fw_real thetaj;    // reduced temperature of the base point (T_j - sigma_j / C)
    fw_real invWidth;  // 1 / (thetaj - Mf) forward, 1 / (Af - thetaj) reverse; 0: nothing left
    fw_real gT, gS;
};

// The transcendental part of the closed forms at a point: Z of the segment's zone (unclamped),
// cos and sin of pi Z clamped to [0, 1], xi'(sigma) (forward only).
struct FwKin {
    fw_real Z, c, s, xiP;
};

// The electrical and thermal pieces of the rates at a point (T, sigma, xi): the strain (3.21),
// rho(xi) Lu / A (3.43), the Joule power per V^2 R_w / (R_w + R_s)^2 and its d/dR_w (2.39), the
// convective loss at h scale 1 (2.39, 2.41) and its d/dT. fwCommit needs them to classify the next
// interval and keeps them, so the next step's linearisation at the same point does not compute them
// again (the loss and its slope share h(T) As: docs/decisions.md 66).
struct FwElectrics {
    fw_real eps, rL, jPerV2, dJdR, lossPerH, dLossDT;
};

// kin and psi1-psi4 (the fractions' derivatives, 3.60-3.66): the segment's FwKin and fractions at
// (T, sigma), kept by fwCommit so the next step's linearisation at the same point evaluates no
// transcendental function and no fraction again; el: the same for the electrics at (T, sigma, xi).
struct FwWire {
    fw_real T, sigma, xi, xiS;
    FwSegment seg;
    FwKin kin;
    fw_real psi1, psi2, psi3, psi4;
    FwElectrics el;
};
// FwElectrics at (T, sigma, xi).
void fwElectrics(fw_real T, fw_real sigma, fw_real xi, FwElectrics* el);

// ekf-aug's scales of h and Cv (6.33-6.34); {1, 1, true} for the 2-state filter. unit: both are
// exactly 1, so the rates skip their products (the same numbers, ~5 operations fewer a step).
struct FwAdjust {
    fw_real hScale, cvScale;
    bool unit;
};

struct FwFractions {
    fw_real xi, xiS, psi1, psi2, psi3, psi4;
};

struct FwRates {
    fw_real dT, dsigma;
};

// The parameter set's rest state (3.6.1.3), passive, memory at the start.
void fwInitialWire(FwWire* w);
// Closed-form fractions and their derivatives (2.22-2.36, 3.59-3.67) for the segment.
void fwFractions(const FwSegment& seg, fw_real T, fw_real sigma, FwFractions* f);
// [dT/dt, dsigma/dt] (3.57-3.58, consistent form: sma_model.h) for the frozen segment, split as
// f = a + b V^2: the voltage enters only through the Joule power V^2 R_w / (R_w + R_s)^2 (2.39),
// so at a fixed state the rates are exactly affine in V^2. Also the pieces ekf-aug's derivatives
// with respect to its h and Cv scales need (6.33-6.34).
struct FwRatesAB {
    fw_real aT, aS, bT, bS;
    fw_real F5;        // dsigma/dT on the path
    fw_real invCap;    // 1 / (Vm (Cv - lambda (psi2 + psi1 F5)))  (B.27)
    fw_real lossPerH;  // the convective loss divided by the h scale, W
    fw_real VmCv;      // d cap / d cvScale: Vm Cv without ekf-aug's scale (1e-3 of it at B.27's floor)
};
FwRatesAB fwRatesAB(fw_real T, fw_real sigma, const FwSegment& seg, const FwAdjust& a);
// The rates near the wire's committed point (T0, sigma0) over one step, f = a + b V^2 with a and b
// to first order in x - x0 (fw_ekf.cpp): f0 there and the Jacobians Aa = d a / d [T, sigma],
// Ab = d b / d [T, sigma], analytic (docs/decisions.md 44): the chain rule through B.7/B.13 (F5),
// B.27 (the capacity), 2.39/2.41 (the loss and the Joule power) and 3.43 (R_w) down to the closed
// forms' first and second derivatives (2.22-2.28, 3.60-3.66), from the one evaluation at the wire's
// cached FwKin. a: the adjustment there, dHScaleDT its h scale's d/dT (ekf-aug's alpha1, 6.33).
// frozen: the fractions frozen there (psi = 0: passive, or nothing left to transform), so F5 is
// constant and the sigma rows are F5 times the T rows: the rates move along u = [1, F5] only, which
// the EKFs' Taylor step and covariance use (docs/decisions.md 60). A frozen L holds the T rows alone
// (Aa[0][1] = Ab[0][0] = 0 there) and f0's aT, bT but not aS, bS: the sigma rows are F5 times them,
// not formed (docs/decisions.md 66).
struct FwLinear {
    fw_real T0, S0;
    FwRatesAB f0;
    fw_real Aa[2][2], Ab[2][2];
    bool frozen;
};
// At a segment's base point (the zone's first step) L is the strip's side, where the wire goes, for
// the mean; the host's A is a forward difference, whose + step leaves the strip in one column (T in
// the forward zone, sigma in the reverse), clamped there: that column for the covariance in *hc
// (hc->on), when hc is given (docs/decisions.md 46).
struct FwHostColumn {
    bool on;
    uint8_t x;
    fw_real a[2], b[2];  // column x of Aa and Ab
};
// ratesOnly: L's point and f0 alone, its Jacobian left as it is (fw_ekf.cpp carries it by its drift:
// docs/decisions.md 71); false, with L's f0 overwritten, where the point is frozen (the caller then
// linearises in full).
bool fwLinearize(const FwWire& w, const FwAdjust& a, fw_real dHScaleDT, FwLinear* L, FwHostColumn* hc,
                 bool ratesOnly = false);
// A segment starting at (T, sigma) with fractions (xi, xiS) (2.7.2 (c)), and the closed forms'
// transcendental part of a point in it: what fwCommit keeps in the wire (for the host's test).
void fwStartSegment(FwSegment* s, uint8_t status, fw_real T, fw_real sigma, fw_real xi, fw_real xiS);
FwKin fwKinAt(const FwSegment& seg, fw_real T, fw_real sigma);
inline FwRates fwRatesAt(const FwRatesAB& r, fw_real V2) {
    FwRates f;
    f.dT = r.aT + r.bT * V2;
    f.dsigma = r.aS + r.bS * V2;
    return f;
}
// Gamma (3.50) and its gradient [dR/dT, dR/dsigma], from the same closed forms. Z: the segment's Z
// at (T, sigma) where the caller has it (the mean's step ends there: docs/decisions.md 74), else NaN.
// curv (when given): dR/dxi kXi cos pi Z inside a zone, else 0: Gamma's Hessian is
// 2 curv g g^T with g = [gT, gS] (FwSegment), what ekf-aug's S takes for the prior's spread of Z
// (docs/decisions.md 80).
fw_real fwMeasurement(fw_real T, fw_real sigma, const FwSegment& seg, fw_real Z, fw_real* dRdT, fw_real* dRdSigma,
                      fw_real* curv = 0);
// The posterior bookkeeping of 5.4.1 / 6.2.1: fractions at (T, sigma), then zone and memory
// for the next interval at voltage V, given as V2 = V^2 (SmaModel::commitFractions + beginStep).
void fwCommit(FwWire* w, fw_real T, fw_real sigma, fw_real V2, const FwAdjust& a);
// Z of an active segment's zone at (T, sigma), unclamped (A.2, A.14); 0 for a segment with
// nothing left to transform (invWidth = 0).
fw_real fwZoneZ(const FwSegment& seg, fw_real T, fw_real sigma);
// Displacement from the start (4.1: the laser is zeroed there).
fw_real fwDisplacement(fw_real sigma);
