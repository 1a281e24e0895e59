#include "fw_ekf.h"

#include <avr/pgmspace.h>
#include <math.h>

#include "fw_params.h"

namespace {
// Forward-difference steps for single precision (see fw_ekf.h).
const float kStepT = 1e-2f;      // C
const float kStepSigma = 1e-1f;  // MPa
const float kStepAlpha1 = 1e-5f; // 1/C
const float kStepAlpha2 = 1e-3f;
const float kStepW = 1e-3f;
const uint8_t kMaxSubsteps = 10;  // 10 Hz at the slowest rate the firmware streams

struct Aug {
    bool on;
    float alpha1, alpha2;
};

inline float maxf(float a, float b) { return a > b ? a : b; }

// The rates with ekf-aug's scales at the stage's T (6.33-6.34), or unscaled.
__attribute__((noinline)) FwRates rates(float T, float sigma, const FwSegment& seg, float V, const Aug& aug, float wT = 0.0f) {
    FwAdjust a = {1.0f, 1.0f};
    if (aug.on) {
        a.hScale = maxf(FW_AUG_MIN_SCALE, 1.0f + aug.alpha1 * (T - FW_T_AMB) + wT);
        a.cvScale = maxf(FW_AUG_MIN_SCALE, 1.0f + aug.alpha2 + wT);
    }
    return fwRates(T, sigma, seg, V, a);
}

FwAdjust adjustOf(const FwEkf* e) {
    FwAdjust a = {1.0f, 1.0f};
    if (e->form == FW_EKF_AUG) {
        a.hScale = maxf(FW_AUG_MIN_SCALE, 1.0f + e->x[2] * (e->x[0] - FW_T_AMB));
        a.cvScale = maxf(FW_AUG_MIN_SCALE, 1.0f + e->x[3]);
    }
    return a;
}

// One Dormand-Prince RK5(4) step (numerics/runge_kutta.h) of (T, sigma), voltage linear from va
// over h; k1 given (the rates at the start). The tableau lives in flash.
const float kDpA[15] PROGMEM = {1.0f / 5,
                                3.0f / 40, 9.0f / 40,
                                44.0f / 45, -56.0f / 15, 32.0f / 9,
                                19372.0f / 6561, -25360.0f / 2187, 64448.0f / 6561, -212.0f / 729,
                                9017.0f / 3168, -355.0f / 33, 46732.0f / 5247, 49.0f / 176, -5103.0f / 18656};
const float kDpC[5] PROGMEM = {1.0f / 5, 3.0f / 10, 4.0f / 5, 8.0f / 9, 1.0f};
const float kDpB[6] PROGMEM = {35.0f / 384, 0.0f, 500.0f / 1113, 125.0f / 192, -2187.0f / 6784, 11.0f / 84};

__attribute__((noinline)) void dopri(float* y, const FwRates& k1, const FwSegment& seg, float h, float va, float vb,
                                     const Aug& aug) {
    const float slope = (vb - va) / h;
    FwRates k[6];
    k[0] = k1;
    uint8_t a = 0;
    for (uint8_t stage = 1; stage < 6; ++stage) {
        float T = 0.0f, S = 0.0f;
        for (uint8_t j = 0; j < stage; ++j, ++a) {
            const float c = pgm_read_float(&kDpA[a]);
            T += c * k[j].dT;
            S += c * k[j].dsigma;
        }
        const float ct = pgm_read_float(&kDpC[stage - 1]);
        k[stage] = rates(y[0] + h * T, y[1] + h * S, seg, stage == 5 ? vb : va + slope * ct * h, aug);
    }
    float T = 0.0f, S = 0.0f;
    for (uint8_t j = 0; j < 6; ++j) {
        const float b = pgm_read_float(&kDpB[j]);
        T += b * k[j].dT;
        S += b * k[j].dsigma;
    }
    y[0] += h * T;
    y[1] += h * S;
}

// The mean over dt in substeps (ThesisFilterModel::propagate): the first uses the posterior's
// segment and k1 = f0; later ones re-classify a copy of the wire at their start. Leaves in
// *segOut the segment the prior belongs to.
__attribute__((noinline)) void propagate(const FwEkf* e, float* y, const FwRates& f0, float dt, float V0, float V1, FwSegment* segOut) {
    uint8_t n = 1;
    const float q = dt / FW_MAX_STEP_S - 0.05f;
    while (n < kMaxSubsteps && (float)n < q) ++n;  // ceil(dt / 0.01 - 0.05), at least 1
    const float h = dt / n;
    Aug aug = {e->form == FW_EKF_AUG, e->x[2], e->x[3]};
    FwWire w = e->wire;
    for (uint8_t i = 0; i < n; ++i) {
        const float va = V0 + (V1 - V0) * ((float)i / n);
        const float vb = V0 + (V1 - V0) * ((float)(i + 1) / n);
        FwRates k1 = f0;
        if (i > 0) {
            FwAdjust a = {1.0f, 1.0f};
            if (aug.on) {
                a.hScale = maxf(FW_AUG_MIN_SCALE, 1.0f + aug.alpha1 * (y[0] - FW_T_AMB));
                a.cvScale = maxf(FW_AUG_MIN_SCALE, 1.0f + aug.alpha2);
            }
            fwCommit(&w, y[0], y[1], va, a);
            k1 = rates(y[0], y[1], w.seg, va, aug);
        }
        dopri(y, k1, w.seg, h, va, vb, aug);
    }
    *segOut = w.seg;
}

__attribute__((noinline)) void symmetrize(FwEkf* e) {
    for (uint8_t i = 0; i < e->n; ++i)
        for (uint8_t j = i + 1; j < e->n; ++j) e->P[i][j] = e->P[j][i] = 0.5f * (e->P[i][j] + e->P[j][i]);
}

// (a): J = R_DP(A dt) = I + Z (I + Z/2 (I + Z/3 (I + Z/4 (I + Z/5 (I + Z/5))))), P- = J P J^T + q I.
__attribute__((noinline)) void covarianceExplicit(FwEkf* e, const float A[2][2], float dt) {
    float Z[2][2], R[2][2] = {{1, 0}, {0, 1}};
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) Z[i][j] = A[i][j] * dt;
    static const float div[6] = {5, 5, 4, 3, 2, 1};
    for (uint8_t k = 0; k < 6; ++k) {
        float N[2][2];
        for (uint8_t i = 0; i < 2; ++i)
            for (uint8_t j = 0; j < 2; ++j) N[i][j] = (i == j ? 1.0f : 0.0f) + (Z[i][0] * R[0][j] + Z[i][1] * R[1][j]) / div[k];
        for (uint8_t i = 0; i < 2; ++i)
            for (uint8_t j = 0; j < 2; ++j) R[i][j] = N[i][j];
    }
    float JP[2][2], P2[2][2];
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) JP[i][j] = R[i][0] * e->P[0][j] + R[i][1] * e->P[1][j];
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) P2[i][j] = JP[i][0] * R[j][0] + JP[i][1] * R[j][1] + (i == j ? FW_Q : 0.0f);
    for (uint8_t i = 0; i < 2; ++i)
        for (uint8_t j = 0; j < 2; ++j) e->P[i][j] = P2[i][j];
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
    const FwSegment& seg = e->wire.seg;
    const float T = e->x[0], S = e->x[1];
    const FwRates f0 = rates(T, S, seg, V0, a);
    // A = df/dx at the posterior (3.51-3.52; 6.41): forward differences of the rates.
    const FwRates fT = rates(T + kStepT, S, seg, V0, a);
    const FwRates fS = rates(T, S + kStepSigma, seg, V0, a);
    float y[2] = {T, S};
    FwSegment segPrior;
    propagate(e, y, f0, dt, V0, V1, &segPrior);
    if (aug) {
        const Aug a1 = {true, e->x[2] + kStepAlpha1, e->x[3]};
        const Aug a2 = {true, e->x[2], e->x[3] + kStepAlpha2};
        const FwRates fa1 = rates(T, S, seg, V0, a1);
        const FwRates fa2 = rates(T, S, seg, V0, a2);
        const FwRates fw = rates(T, S, seg, V0, a, kStepW);
        const float A[2][4] = {{(fT.dT - f0.dT) / kStepT, (fS.dT - f0.dT) / kStepSigma, (fa1.dT - f0.dT) / kStepAlpha1,
                                (fa2.dT - f0.dT) / kStepAlpha2},
                               {(fT.dsigma - f0.dsigma) / kStepT, (fS.dsigma - f0.dsigma) / kStepSigma,
                                (fa1.dsigma - f0.dsigma) / kStepAlpha1, (fa2.dsigma - f0.dsigma) / kStepAlpha2}};
        const float lambda[2] = {(fw.dT - f0.dT) / kStepW, (fw.dsigma - f0.dsigma) / kStepW};
        covarianceAug(e, A, lambda, dt);
    } else {
        const float A[2][2] = {{(fT.dT - f0.dT) / kStepT, (fS.dT - f0.dT) / kStepSigma},
                               {(fT.dsigma - f0.dsigma) / kStepT, (fS.dsigma - f0.dsigma) / kStepSigma}};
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
