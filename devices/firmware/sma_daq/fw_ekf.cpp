#include "fw_ekf.h"

#include <avr/pgmspace.h>
#include <math.h>

#include "fw_params.h"

namespace {
// Forward-difference steps for single precision (see fw_ekf.h).
const float kStepT = 1e-2f;      // C
const float kStepSigma = 1e-1f;  // MPa
const uint8_t kMaxSubsteps = 10;  // 10 Hz at the slowest rate the firmware streams

struct Aug {
    bool on;
    float alpha1, alpha2;
};

inline float maxf(float a, float b) { return a > b ? a : b; }

// ekf-aug's scales of h and Cv at T (6.33-6.34, floored); {1, 1} for the 2-state form.
FwAdjust adjustAt(const Aug& aug, float T) {
    FwAdjust a = {1.0f, 1.0f};
    if (aug.on) {
        a.hScale = maxf(FW_AUG_MIN_SCALE, 1.0f + aug.alpha1 * (T - FW_T_AMB));
        a.cvScale = maxf(FW_AUG_MIN_SCALE, 1.0f + aug.alpha2);
    }
    return a;
}

FwAdjust adjustOf(const FwEkf* e) {
    const Aug aug = {e->form == FW_EKF_AUG, e->x[2], e->x[3]};
    return adjustAt(aug, e->x[0]);
}

// The rates near x0 over one step, f(x, V) = a(x) + b(x) V^2 with a and b to first order in
// x - x0 (forward differences, 3.51-3.52): exact in the voltage, and off the full model only by
// the curvature of the rates over one step's change of state (about 0.1 C, 0.5 MPa), far below
// what the filter resolves; it costs 3 model evaluations per step instead of the 8 of the host's
// Dormand-Prince on the full model (docs/decisions.md, "On-board EKF in single precision").
struct Linear {
    float T0, S0;  // where it was taken
    FwRatesAB f0;
    float Aa[2][2], Ab[2][2];  // d a / d [T, sigma], d b / d [T, sigma]
};

__attribute__((noinline)) void linearize(Linear* L, float T, float S, const FwSegment& seg, const Aug& aug) {
    L->T0 = T;
    L->S0 = S;
    FwRatesAB f[3];
    fwRatesAB3(T, S, kStepT, kStepSigma, seg, adjustAt(aug, T), adjustAt(aug, T + kStepT), f);
    L->f0 = f[0];
    const FwRatesAB& fT = f[1];
    const FwRatesAB& fS = f[2];
    const float iT = 1.0f / kStepT, iS = 1.0f / kStepSigma;
    L->Aa[0][0] = (fT.aT - L->f0.aT) * iT;
    L->Aa[1][0] = (fT.aS - L->f0.aS) * iT;
    L->Aa[0][1] = (fS.aT - L->f0.aT) * iS;
    L->Aa[1][1] = (fS.aS - L->f0.aS) * iS;
    L->Ab[0][0] = (fT.bT - L->f0.bT) * iT;
    L->Ab[1][0] = (fT.bS - L->f0.bS) * iT;
    L->Ab[0][1] = (fS.bT - L->f0.bT) * iS;
    L->Ab[1][1] = (fS.bS - L->f0.bS) * iS;
}

// One step of (T, sigma) over h on the linearised rates with the voltage linear from va to vb:
// w' = c(t) + A w, w = x - x0, c(t) = a0 + b0 V(t)^2 (a quadratic in t), A = Aa + Ab va^2. Its Taylor
// polynomial to h^6: w(h) = w(0) + sum h^k/k! d_k, d1 = c0 + A w(0), d2 = c1 + A d1, d3 = 2 c2 + A d2,
// d_k = A d_(k-1).
// This is what the host's Dormand-Prince step (3.6.1.2, numerics/runge_kutta.h) computes for
// these rates up to its own O(h^6) error: the six stages of the DP step cost 6 rate evaluations,
// the polynomial 5 products of a 2x2 matrix with a vector. Keeping A at va instead of following
// V(t)^2 through the step changes w by h^2 |Ab| d(V^2) |w|, below 1e-7 C at 100 Hz.
__attribute__((noinline)) void taylorStep(float* y, const Linear& L, float h, float va, float vb) {
    const float s = (vb - va) / h, va2 = va * va;
    const float A[2][2] = {{L.Aa[0][0] + L.Ab[0][0] * va2, L.Aa[0][1] + L.Ab[0][1] * va2},
                           {L.Aa[1][0] + L.Ab[1][0] * va2, L.Aa[1][1] + L.Ab[1][1] * va2}};
    const float c1f = 2.0f * va * s, c2f = 2.0f * s * s;  // d(V^2)/dt and d2(V^2)/dt2
    const float w0T = y[0] - L.T0, w0S = y[1] - L.S0;
    float dT = L.f0.aT + L.f0.bT * va2 + A[0][0] * w0T + A[0][1] * w0S;  // d1
    float dS = L.f0.aS + L.f0.bS * va2 + A[1][0] * w0T + A[1][1] * w0S;
    float wT = h * dT, wS = h * dS;
    float hk = h;  // h^k / k!
    for (uint8_t k = 2; k <= 6; ++k) {
        float nT = A[0][0] * dT + A[0][1] * dS, nS = A[1][0] * dT + A[1][1] * dS;
        if (k == 2) {
            nT += L.f0.bT * c1f;
            nS += L.f0.bS * c1f;
        } else if (k == 3) {
            nT += L.f0.bT * c2f;
            nS += L.f0.bS * c2f;
        }
        dT = nT;
        dS = nS;
        hk *= h / k;
        wT += hk * dT;
        wS += hk * dS;
    }
    y[0] += wT;
    y[1] += wS;
}

// The mean over dt in substeps (ThesisFilterModel::propagate): later substeps re-classify a copy
// of the wire at their start; the posterior's linearisation L0 serves them while the zone stays
// (a longer interval, e.g. after a lost sample, then costs no more rate evaluations: a slow step
// must not make the next one slower), a new zone is linearised where it starts. Leaves in *segOut
// the segment the prior belongs to.
__attribute__((noinline)) void propagate(const FwEkf* e, float* y, const Linear& L0, float dt, float V0, float V1,
                                         FwSegment* segOut) {
    uint8_t n = 1;
    const float q = dt / FW_MAX_STEP_S - 0.05f;
    while (n < kMaxSubsteps && (float)n < q) ++n;  // ceil(dt / 0.01 - 0.05), at least 1
    const float h = dt / n;
    const Aug aug = {e->form == FW_EKF_AUG, e->x[2], e->x[3]};
    FwWire w = e->wire;
    Linear L = L0;
    for (uint8_t i = 0; i < n; ++i) {
        const float va = V0 + (V1 - V0) * ((float)i / n);
        const float vb = V0 + (V1 - V0) * ((float)(i + 1) / n);
        if (i > 0) {
            const uint8_t zone = w.seg.status;
            fwCommit(&w, y[0], y[1], va, adjustAt(aug, y[0]));
            if (w.seg.status != zone) linearize(&L, y[0], y[1], w.seg, aug);
        }
        taylorStep(y, L, h, va, vb);
    }
    *segOut = w.seg;
}

__attribute__((noinline)) void symmetrize(FwEkf* e) {
    for (uint8_t i = 0; i < e->n; ++i)
        for (uint8_t j = i + 1; j < e->n; ++j) e->P[i][j] = e->P[j][i] = 0.5f * (e->P[i][j] + e->P[j][i]);
}

// (a): J = R_DP(A dt), the DP stability polynomial I + Z + Z^2/2 + ... + Z^5/120 + Z^6/600 of
// Z = A dt (ThesisEkfExplicit::predict), by Cayley-Hamilton: Z^k = p_k Z + q_k I with
// p_{k+1} = tr p_k + q_k, q_{k+1} = -det p_k. Then P- = J P J^T + q I.
__attribute__((noinline)) void covarianceExplicit(FwEkf* e, const float A[2][2], float dt) {
    const float Z[2][2] = {{A[0][0] * dt, A[0][1] * dt}, {A[1][0] * dt, A[1][1] * dt}};
    const float tr = Z[0][0] + Z[1][1], det = Z[0][0] * Z[1][1] - Z[0][1] * Z[1][0];
    static const float c[7] PROGMEM = {1.0f, 1.0f, 1.0f / 2, 1.0f / 6, 1.0f / 24, 1.0f / 120, 1.0f / 600};
    float p = 1.0f, q = 0.0f, alpha = 1.0f, beta = 1.0f;  // k = 0 and k = 1 terms
    for (uint8_t k = 2; k <= 6; ++k) {
        const float pn = tr * p + q;
        q = -det * p;
        p = pn;
        const float ck = pgm_read_float(&c[k]);
        alpha += ck * q;
        beta += ck * p;
    }
    const float J[2][2] = {{alpha + beta * Z[0][0], beta * Z[0][1]}, {beta * Z[1][0], alpha + beta * Z[1][1]}};
    float JP[2][2], P2[2][2];
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) JP[i][j] = J[i][0] * e->P[0][j] + J[i][1] * e->P[1][j];
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j <= i; ++j) P2[i][j] = JP[i][0] * J[j][0] + JP[i][1] * J[j][1] + (i == j ? FW_Q : 0.0f);
    e->P[0][0] = P2[0][0];
    e->P[1][1] = P2[1][1];
    e->P[0][1] = e->P[1][0] = P2[1][0];
}

// (b): J = [B C; 0 I] with B = I + M1 + M1^2/2, C = M2 + M1 M2/2 (M = A dt, 6.30; rows 3-4 of A
// are zero), P- = J P J^T + q dt^2 Lambda Lambda^T (6.29, 6.31, 6.42).
__attribute__((noinline)) void covarianceAug(FwEkf* e, const float A[2][4], const float lambda[2], float dt) {
    float M[2][4], J[2][4];
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 4; ++j) M[i][j] = A[i][j] * dt;
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 4; ++j) J[i][j] = (i == j ? 1.0f : 0.0f) + M[i][j] + 0.5f * (M[i][0] * M[0][j] + M[i][1] * M[1][j]);
    float JP[2][4];  // top rows of J P
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 4; ++j) {
            float s = 0;
            for (uint8_t k = 0; k < 4; ++k) s += J[i][k] * e->P[k][j];
            JP[i][j] = s;
        }
    float top[2][2];
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) {
            float s = 0;
            for (uint8_t k = 0; k < 4; ++k) s += JP[i][k] * J[j][k];
            top[i][j] = s;
        }
    const float qd = FW_Q * dt * dt;
    for (uint8_t i = 0; i < 2; ++i) {
        for (uint8_t j = 0; j < 2; ++j) e->P[i][j] = top[i][j];
        for (uint8_t j = 2; j < 4; ++j) e->P[i][j] = e->P[j][i] = JP[i][j];  // (J P J^T)_{i,j>=2} = (J P)_{ij}
    }
    e->P[0][0] += qd * lambda[0] * lambda[0];
    e->P[0][1] += qd * lambda[0] * lambda[1];
    e->P[1][0] += qd * lambda[0] * lambda[1];
    e->P[1][1] += qd * (lambda[1] * lambda[1] + 1.0f);
    e->P[2][2] += qd;
    e->P[3][3] += qd;
}

__attribute__((noinline)) bool predict(FwEkf* e, float dt, float V0, float V1) {
    const bool aug = e->form == FW_EKF_AUG;
    const Aug a = {aug, e->x[2], e->x[3]};
    Linear L;
    linearize(&L, e->x[0], e->x[1], e->wire.seg, a);
    const float V2 = V0 * V0;
    // A = df/dx at the posterior and V0 (3.51-3.52; 6.41).
    const float A[2][2] = {{L.Aa[0][0] + L.Ab[0][0] * V2, L.Aa[0][1] + L.Ab[0][1] * V2},
                           {L.Aa[1][0] + L.Ab[1][0] * V2, L.Aa[1][1] + L.Ab[1][1] * V2}};
    float y[2] = {e->x[0], e->x[1]};
    FwSegment segPrior;
    propagate(e, y, L, dt, V0, V1, &segPrior);
    if (aug) {
        // The alpha columns of A (6.41) and Lambda (6.42) from the model's own pieces: h enters
        // the loss and Cv the capacity linearly, d/d alpha of (joule - hs loss)/cap (6.33-6.34).
        const FwRates f0 = fwRatesAt(L.f0, V2);
        const float dLoss = -L.f0.lossPerH * L.f0.invCap;        // d dT/dt / d hScale
        const float dCap = -f0.dT * L.f0.VmCv * L.f0.invCap;     // d dT/dt / d cvScale
        const float dA1 = (e->x[0] - FW_T_AMB) * dLoss, dW = dLoss + dCap;
        const float Aaug[2][4] = {{A[0][0], A[0][1], dA1, dCap}, {A[1][0], A[1][1], L.f0.F5 * dA1, L.f0.F5 * dCap}};
        const float lambda[2] = {dW, L.f0.F5 * dW};
        covarianceAug(e, Aaug, lambda, dt);
    } else {
        covarianceExplicit(e, A, dt);
    }
    e->x[0] = y[0];
    e->x[1] = y[1];
    e->wire.seg = segPrior;
    symmetrize(e);
    return isfinite(y[0]) && isfinite(y[1]);
}

// Scalar measurement update (3.8-3.10). (a): Joseph form; (b): P - b b^T / S, b = P H^T.
__attribute__((noinline)) bool correct(FwEkf* e, float z) {
    if (!isfinite(z)) return true;  // no measurement: prediction only
    float H0, H1;
    const float zPred = fwMeasurement(e->x[0], e->x[1], e->wire.seg, &H0, &H1);
    float b[4];
    for (uint8_t i = 0; i < e->n; ++i) b[i] = e->P[i][0] * H0 + e->P[i][1] * H1;
    const float S = H0 * b[0] + H1 * b[1] + FW_R;
    if (!(S > 0.0f) || !isfinite(S)) return false;
    const float innov = z - zPred;
    float K[4];
    for (uint8_t i = 0; i < e->n; ++i) {
        K[i] = b[i] / S;
        e->x[i] += K[i] * innov;
    }
    if (e->n == 2) {
        const float A[2][2] = {{1.0f - K[0] * H0, -K[0] * H1}, {-K[1] * H0, 1.0f - K[1] * H1}};
        float AP[2][2], P2[2][2];
        for (uint8_t i = 0; i < 2; ++i)
            for (uint8_t j = 0; j < 2; ++j) AP[i][j] = A[i][0] * e->P[0][j] + A[i][1] * e->P[1][j];
        for (uint8_t i = 0; i < 2; ++i)
            for (uint8_t j = 0; j < 2; ++j) P2[i][j] = AP[i][0] * A[j][0] + AP[i][1] * A[j][1] + FW_R * K[i] * K[j];
        for (uint8_t i = 0; i < 2; ++i)
            for (uint8_t j = 0; j < 2; ++j) e->P[i][j] = P2[i][j];
    } else {
        for (uint8_t i = 0; i < 4; ++i)
            for (uint8_t j = 0; j <= i; ++j) e->P[i][j] = e->P[j][i] = e->P[i][j] - b[i] * b[j] / S;
    }
    for (uint8_t i = 0; i < e->n; ++i)
        if (!(e->P[i][i] > 0.0f) || !isfinite(e->x[i])) return false;
    return true;
}

__attribute__((noinline)) bool plausible(const FwEkf* e) {  // ThesisFilterModel::plausible
    return isfinite(e->x[0]) && isfinite(e->x[1]) && e->x[0] > -100.0f && e->x[0] < 1000.0f && e->x[1] > -2000.0f &&
           e->x[1] < 5000.0f;
}

} // namespace

void fwEkfReset(FwEkf* e, uint8_t form) {
    e->form = form;
    e->n = form == FW_EKF_AUG ? 4 : 2;
    e->started = e->diverged = false;
    fwInitialWire(&e->wire);
    e->lastZone = e->wire.seg.status;
    for (uint8_t i = 0; i < 4; ++i) {
        e->x[i] = 0.0f;
        for (uint8_t j = 0; j < 4; ++j) e->P[i][j] = 0.0f;
    }
    e->x[0] = e->wire.T;
    e->x[1] = e->wire.sigma;
    e->P[0][0] = FW_P0_T;
    e->P[1][1] = FW_P0_SIGMA;
    e->P[2][2] = FW_AUG_ALPHA1_SD * FW_AUG_ALPHA1_SD;
    e->P[3][3] = FW_AUG_ALPHA2_SD * FW_AUG_ALPHA2_SD;
    e->lastMs = 0;
    e->lastV = 0.0f;
}

void fwEkfStep(FwEkf* e, uint32_t t_ms, float V, float z) {
    if (e->diverged) return;  // holds the last good estimate until the next handshake
    FwEkf before = *e;
    e->lastZone = e->wire.seg.status;
    if (e->started) {
        const int32_t dms = (int32_t)(t_ms - e->lastMs);  // wraps like the device clock
        const float dt = 1e-3f * (float)dms;
        if (dms > 0 && (!predict(e, dt, e->lastV, V) || !plausible(e))) {
            *e = before;
            e->diverged = true;
            return;
        }
    }
    if (!correct(e, z) || !plausible(e)) {
        *e = before;
        e->diverged = true;
        return;
    }
    if (!e->started || (int32_t)(t_ms - e->lastMs) > 0) e->lastMs = t_ms;
    e->started = true;
    e->lastV = V;
    if (e->form == FW_EKF_AUG) {  // ThesisEkfAug::clampExtra
        e->x[2] = e->x[2] < -1e-2f ? -1e-2f : (e->x[2] > 1e-2f ? 1e-2f : e->x[2]);
        e->x[3] = e->x[3] < -0.9f ? -0.9f : (e->x[3] > 2.0f ? 2.0f : e->x[3]);
    }
    fwCommit(&e->wire, e->x[0], e->x[1], V, adjustOf(e));
}

float fwEkfDisplacement(const FwEkf* e) { return fwDisplacement(e->x[1]); }
