#pragma once
// The thesis EKFs on board (thesis chapter 7), single precision, one step per sample:
//  (a) FW_EKF_EXPLICIT: the 2-state explicit EKF of 3.6.1.2 on [T, sigma], the host's
//      "ekf-explicit" (core/estimators/thesis_ekf_explicit.*): one Dormand-Prince step of
//      3.57-3.58 per 10 ms with the voltage linear between samples, J = the DP stability
//      polynomial of A = df/dx (analytic, at the posterior), H from the closed
//      forms, P- = J P J^T + q I, Joseph-form update (3.8-3.10).
//  (b) FW_EKF_AUG: the 4-state augmented EKF of 6.5 on [T, sigma, alpha1, alpha2], the host's
//      "ekf-aug" (thesis_ekf_aug.*): h and Cv scaled by 6.33-6.34, J = I + A dt + (A dt)^2/2
//      (6.30), Jw = Lambda dt (6.31, 6.42), P- = J P J^T + Jw q Jw^T (6.29).
// The zone bookkeeping after every posterior is fwCommit (fw_ekf_model.h). Differences from the
// host's double-precision forms, all for single precision and the AVR's ~200 cycles a float
// operation (docs/decisions.md 31, 40): the mean steps the rates linearised over the interval by
// their Taylor polynomial to h^2 (what the DP step computes for them to (h|A|)^3/6; decision 71),
// J of (a) to the same order, A is analytic (fwLinearize) instead of the host's forward
// differences, and inside a zone (a) takes it in full every 4th step only, carried between by its
// drift (decision 71), H
// comes from the closed forms' exact derivatives instead of forward differences of Gamma, both
// update P as P - P H^T H P / S (algebraically the Joseph form for the optimal gain), cos/sin
// of pi Z are polynomials (|error| <= 7e-6), and where the fractions are frozen (passive) the mean
// and J P J^T are taken along the one direction u = [1, F5] the rates move in (A = u r^T there:
// the same J to rounding, fewer operations; docs/decisions.md 60).
#include <stdint.h>

#include "fw_ekf_model.h"

enum FwEkfForm : uint8_t { FW_EKF_EXPLICIT = 0, FW_EKF_AUG = 1 };

struct FwEkf {
    uint8_t form;
    uint8_t n;  // state size: 2 or 4
    bool started, diverged;
    uint8_t lastZone;  // the zone in effect over the last interval (Estimate::zone)
    uint8_t linAge;    // steps since L's last full linearisation in this segment (0: none; fw_ekf.cpp's carry)
    fw_real x[4];
    fw_real P[4][4];
    uint32_t lastMs;  // device time of the last sample: dt from integer ms, exact like the host's
    fw_real lastV, lastV2;  // the last sample's V and V^2 (one multiply a step: docs/decisions.md 79)
    FwAdjust adj;  // (b)'s scales at the wire's committed point, as fwCommit took them (6.33-6.34)
    FwWire wire;
};

void fwEkfReset(FwEkf* e, uint8_t form);
// One sample at device time t_ms with the wire voltage V and measured resistance z (NaN: no
// measurement, time update only).
void fwEkfStep(FwEkf* e, uint32_t t_ms, fw_real V, fw_real z);
fw_real fwEkfDisplacement(const FwEkf* e);
