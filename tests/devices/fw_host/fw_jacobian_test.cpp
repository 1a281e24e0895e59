// The on-board model's analytic Jacobian (fwLinearize, devices/firmware/sma_daq/fw_ekf_model.cpp)
// against central differences of its own rates (fwRatesAB), both built here in double with exact
// cos/sin (FW_REAL=double, FW_EXACT_TRIG): this checks the derivation through B.7/B.13, B.27, 2.39/
// 2.41, 3.43 and the closed forms' second derivatives, and H (3.53-3.54), not float rounding or the polynomials
// (issue 22, docs/decisions.md 44). States across the passive, forward and reverse zones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "fw_ekf_model.h"
#include "fw_params.h"

namespace {

// ekf-aug's scales at T (6.33-6.34); {1, 1} for alpha = 0.
FwAdjust adjustAt(double alpha1, double alpha2, double T) {
    return FwAdjust{1.0 + alpha1 * (T - FW_T_AMB), 1.0 + alpha2, false};
}

struct Worst {
    double rel = 0.0;
    std::string where;
    int n = 0, skipped = 0, floored = 0;  // floored: of the skipped, alpha columns checked at B.27's floor
};

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

void note(Worst* w, double an, double cd, double floor, const std::string& what) {
    // Relative to the entry, or to floor: 1e-6 of the column's largest, or the rates' rounding over
    // the step (where xi' is saturated, d F5 / d sigma is ~1e-13 and its difference is rounding).
    const double rel = std::fabs(an - cd) / std::max(std::fabs(cd), floor);
    if (rel > w->rel) {
        w->rel = rel;
        w->where = what + " analytic " + fmt(an) + " central " + fmt(cd);
    }
}

void checkAlpha(const FwSegment& seg, double T, double sigma, double alpha1, double alpha2, const FwLinear& L,
                Worst* w);

// B.27's capacity floored at (T, sigma) and at the cvScale differences' ends: the capacity without
// the floor (the rates' own, rebuilt from a floor-free scale) is below 1e-3 Vm Cv with a margin.
// Vm Cv (2.40) at (T, sigma), without ekf-aug's scale: d cap / d cvScale off B.27's floor.
double vmCvAt(const FwSegment& seg, double T, double sigma) {
    FwFractions f;
    fwFractions(seg, T, sigma, &f);
    return FW_VM * (FW_CVA + (FW_CVM - FW_CVA) * f.xi) * FW_CV_SCALE;
}

bool capacityFloored(const FwSegment& seg, double T, double sigma, double alpha1, double alpha2) {
    const FwAdjust a = adjustAt(alpha1, alpha2, T);
    FwFractions f;
    fwFractions(seg, T, sigma, &f);
    const FwRatesAB r = fwRatesAB(T, sigma, seg, a);
    const double VmCv = vmCvAt(seg, T, sigma) * a.cvScale;
    const double cap = VmCv - FW_VM * FW_LAMBDA * (f.psi2 + f.psi1 * r.F5);  // B.27 without the floor
    return cap < 0.5e-3 * VmCv;
}

// The analytic Jacobian at (T, sigma) in seg against central differences (steps 1e-4 C, 1e-3 MPa).
void check(const FwSegment& seg, double T, double sigma, double alpha1, double alpha2, Worst* w) {
    FwWire wire{};
    wire.T = T;
    wire.sigma = sigma;
    wire.seg = seg;
    wire.kin = fwKinAt(seg, T, sigma);
    FwFractions f;  // what fwCommit keeps in the wire
    fwFractions(seg, T, sigma, &f);
    wire.xi = f.xi;
    wire.xiS = f.xiS;
    wire.psi1 = f.psi1;
    wire.psi2 = f.psi2;
    wire.psi3 = f.psi3;
    wire.psi4 = f.psi4;
    fwElectrics(T, sigma, f.xi, &wire.el);
    FwLinear L;
    fwLinearize(wire, adjustAt(alpha1, alpha2, T), alpha1, &L, nullptr);
    const FwRatesAB r0 = fwRatesAB(T, sigma, seg, adjustAt(alpha1, alpha2, T));
    // Off the model's smooth part: B.27's capacity at its floor (a kink), or next to B.13's pole
    // (|dsigma/dT| > 100 MPa/C, where a central difference is off by its curvature). Counted.
    const bool nearFloor = 1.0 / r0.invCap < 2e-3 * vmCvAt(seg, T, sigma) * adjustAt(alpha1, alpha2, T).cvScale;
    if (std::fabs(r0.F5) > 100.0 || nearFloor) {
        ++w->skipped;
        // At B.27's floor the capacity is 1e-3 Vm Cv: smooth in the scales, so the alpha columns
        // are checked there too (with the floor's own d cap / d cvScale, as the host differences it).
        if (std::fabs(r0.F5) <= 100.0 && capacityFloored(seg, T, sigma, alpha1, alpha2)) {
            checkAlpha(seg, T, sigma, alpha1, alpha2, L, w);
            ++w->floored;
        }
        return;
    }
    const std::string at = "zone " + std::to_string(seg.status) + " T " + std::to_string(T) + " sigma " +
                           std::to_string(sigma) + " alpha1 " + std::to_string(alpha1) + ": ";
    note(w, L.f0.aT, r0.aT, 1e-6 * std::fabs(r0.aT), at + "f0.aT");
    // A frozen L holds the T rows alone: its sigma rows are F5 times them (FwLinear, decision 66).
    const auto sigmaRow = [&L](double sigmaValue, double tValue) { return L.frozen ? L.f0.F5 * tValue : sigmaValue; };
    note(w, sigmaRow(L.f0.bS, L.f0.bT), r0.bS, 1e-6 * std::fabs(r0.bS), at + "f0.bS");
    // Five-point central differences (error O(h^4), steps 2.5e-4 C and 2.5e-3 MPa).
    const double step[2] = {2.5e-4, 2.5e-3};
    const double noiseA = 1e-9 * std::max(std::fabs(r0.aT), std::fabs(r0.aS));  // rounding of a difference
    const double noiseB = 1e-9 * std::max(std::fabs(r0.bT), std::fabs(r0.bS));
    for (int x = 0; x < 2; ++x) {
        double cd[4] = {0, 0, 0, 0};  // aT, aS, bT, bS
        const double weight[4] = {-1.0, 8.0, -8.0, 1.0}, offset[4] = {2.0, 1.0, -1.0, -2.0};
        for (int i = 0; i < 4; ++i) {
            const double dT = x == 0 ? offset[i] * step[0] : 0.0, dS = x == 1 ? offset[i] * step[1] : 0.0;
            const FwRatesAB r = fwRatesAB(T + dT, sigma + dS, seg, adjustAt(alpha1, alpha2, T + dT));
            const double c = weight[i] / (12.0 * step[x]);
            cd[0] += c * r.aT;
            cd[1] += c * r.aS;
            cd[2] += c * r.bT;
            cd[3] += c * r.bS;
        }
        const double sA = std::max({1e-6 * std::fabs(cd[0]), 1e-6 * std::fabs(cd[1]), noiseA / step[x]});
        const double sB = std::max({1e-6 * std::fabs(cd[2]), 1e-6 * std::fabs(cd[3]), noiseB / step[x]});
        const std::string col = x == 0 ? "/dT" : "/dsigma";
        note(w, L.Aa[0][x], cd[0], sA, at + "daT" + col);
        note(w, sigmaRow(L.Aa[1][x], L.Aa[0][x]), cd[1], sA, at + "daS" + col);
        note(w, L.Ab[0][x], cd[2], sB, at + "dbT" + col);
        note(w, sigmaRow(L.Ab[1][x], L.Ab[0][x]), cd[3], sB, at + "dbS" + col);
    }
    // H (3.53-3.54) of the measurement Gamma (3.50) from the same closed forms.
    double H[2];
    fwMeasurement(T, sigma, seg, fwZoneZ(seg, T, sigma), &H[0], &H[1]);  // Z known, as after the mean's step
    for (int x = 0; x < 2; ++x) {
        double dR0, dR1, cdR = 0.0;
        const double weight[4] = {-1.0, 8.0, -8.0, 1.0}, offset[4] = {2.0, 1.0, -1.0, -2.0};
        for (int i = 0; i < 4; ++i)
            cdR += weight[i] / (12.0 * step[x]) *
                   fwMeasurement(T + (x == 0 ? offset[i] * step[0] : 0.0), sigma + (x == 1 ? offset[i] * step[1] : 0.0),
                                 seg, NAN, &dR0, &dR1);
        note(w, H[x], cdR, std::max(1e-6 * std::fabs(cdR), 1e-8 / step[x]), at + (x == 0 ? "dR/dT" : "dR/dsigma"));
    }
    ++w->n;
    checkAlpha(seg, T, sigma, alpha1, alpha2, L, w);
}

// ekf-aug's alpha columns (fw_ekf.cpp predict): d/d hScale = -loss/cap, d/d cvScale = -f VmCv/cap.
void checkAlpha(const FwSegment& seg, double T, double sigma, double alpha1, double alpha2, const FwLinear& L,
                Worst* w) {
    const std::string at = "zone " + std::to_string(seg.status) + " T " + std::to_string(T) + " sigma " +
                           std::to_string(sigma) + " alpha1 " + std::to_string(alpha1) + ": ";
    FwAdjust a = adjustAt(alpha1, alpha2, T), ap = a, am = a;
    const double e = 1e-5;
    ap.hScale += e;
    am.hScale -= e;
    const double cdH = (fwRatesAB(T, sigma, seg, ap).aT - fwRatesAB(T, sigma, seg, am).aT) / (2 * e);
    note(w, -L.f0.lossPerH * L.f0.invCap, cdH, 1e-6 * std::fabs(cdH), at + "daT/dhScale");
    ap = am = a;
    ap.cvScale += e;
    am.cvScale -= e;
    const double cdC = (fwRatesAB(T, sigma, seg, ap).bT - fwRatesAB(T, sigma, seg, am).bT) / (2 * e);
    note(w, -L.f0.bT * L.f0.VmCv * L.f0.invCap, cdC, 1e-6 * std::fabs(cdC), at + "dbT/dcvScale");
}

const double kAlpha[3][2] = {{0.0, 0.0}, {4e-3, 0.3}, {-5e-3, -0.4}};

TEST(FwModelJacobian, PassiveZone) {
    Worst w;
    for (double xi : {0.0, 0.4, 1.0})
        for (double T = 25.0; T <= 95.0; T += 7.0)
            for (double sigma = 40.0; sigma <= 300.0; sigma += 37.0)
                for (const auto& al : kAlpha) {
                    FwSegment seg;
                    fwStartSegment(&seg, FW_PASSIVE, T, sigma, xi, 0.8 * xi);
                    check(seg, T + 0.3, sigma - 2.0, al[0], al[1], &w);
                }
    EXPECT_GT(w.n, 500);
    EXPECT_LT(w.rel, 1e-6) << w.where;
    std::printf("%d states, worst relative error %.2g, %d skipped off the smooth part (%d at B.27's floor, alpha "
                "columns checked there)\n", w.n, w.rel, w.skipped, w.floored);
}

// Forward (2.22-2.23): base points on or inside the strip, states at 0 < Z < 1 of the segment.
TEST(FwModelJacobian, ForwardZone) {
    Worst w;
    for (double theta = FW_MF + 1.0; theta <= FW_MS; theta += 3.0)
        for (double sigmaJ = 40.0; sigmaJ <= 300.0; sigmaJ += 43.0)
            for (double xiJ : {0.0, 0.35})
                for (double Z = 0.04; Z < 1.0; Z += 0.09)
                    for (double dS : {-15.0, 0.0, 25.0})
                        for (const auto& al : kAlpha) {
                            FwSegment seg;
                            fwStartSegment(&seg, FW_FORWARD, theta + sigmaJ / FW_CM, sigmaJ, xiJ, 0.5 * xiJ);
                            const double sigma = sigmaJ + dS;
                            const double T = sigma / FW_CM + theta - Z / seg.invWidth;  // A.2
                            check(seg, T, sigma, al[0], al[1], &w);
                        }
    EXPECT_GT(w.n, 3000);
    EXPECT_LT(w.rel, 1e-6) << w.where;
    std::printf("%d states, worst relative error %.2g, %d skipped off the smooth part (%d at B.27's floor, alpha "
                "columns checked there)\n", w.n, w.rel, w.skipped, w.floored);
}

// Forward with the base point at or below Mf: xi = 1, xiS = xi'(sigma) (A.2, nothing left).
TEST(FwModelJacobian, ForwardComplete) {
    Worst w;
    for (double sigma = 40.0; sigma <= 300.0; sigma += 7.0)
        for (const auto& al : kAlpha) {
            FwSegment seg;
            fwStartSegment(&seg, FW_FORWARD, FW_MF - 3.0 + sigma / FW_CM, sigma, 1.0, 0.7);
            ASSERT_EQ(seg.invWidth, 0.0);
            check(seg, FW_MF - 5.0 + sigma / FW_CM, sigma + 1.0, al[0], al[1], &w);
        }
    EXPECT_GT(w.n, 100);
    EXPECT_LT(w.rel, 1e-6) << w.where;
    std::printf("%d states, worst relative error %.2g, %d skipped off the smooth part (%d at B.27's floor, alpha "
                "columns checked there)\n", w.n, w.rel, w.skipped, w.floored);
}

// Reverse (2.27-2.28): states at 0 < Z < 1 above the base point.
TEST(FwModelJacobian, ReverseZone) {
    Worst w;
    for (double theta = FW_AS; theta < FW_AF - 1.0; theta += 3.0)
        for (double sigmaJ = 40.0; sigmaJ <= 300.0; sigmaJ += 43.0)
            for (double xiJ : {1.0, 0.6})
                for (double Z = 0.04; Z < 1.0; Z += 0.09)
                    for (double dS : {-15.0, 0.0, 25.0})
                        for (const auto& al : kAlpha) {
                            FwSegment seg;
                            fwStartSegment(&seg, FW_REVERSE, theta + sigmaJ / FW_CA, sigmaJ, xiJ, 0.9 * xiJ);
                            const double sigma = sigmaJ + dS;
                            const double T = sigma / FW_CA + theta + Z / seg.invWidth;  // A.14
                            check(seg, T, sigma, al[0], al[1], &w);
                        }
    EXPECT_GT(w.n, 3000);
    EXPECT_LT(w.rel, 1e-6) << w.where;
    std::printf("%d states, worst relative error %.2g, %d skipped off the smooth part (%d at B.27's floor, alpha "
                "columns checked there)\n", w.n, w.rel, w.skipped, w.floored);
}

} // namespace
