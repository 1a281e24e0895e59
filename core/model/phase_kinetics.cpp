#include "model/phase_kinetics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace sma {
namespace {
constexpr double kPi = std::numbers::pi;
// A segment whose base point already sits on (or past) the finish line has nothing left
// to transform; its Z denominator would be ~0 (the guard the issue asks for).
constexpr double kMinWidth_C = 1e-9;
// cos(pi Z) and, inside the span, sin(pi Z) (0 outside), for Z clamped to [0, 1]. At the clamped
// ends cos is exactly 1 or -1 (what std::cos returns there), so a point outside its segment's
// span needs no sincos call (docs/decisions.md, 56); NaN still goes through std::cos.
inline std::pair<double, double> cosSinPiZ(double Z, bool inside) {
    if (inside) return {std::cos(kPi * Z), std::sin(kPi * Z)};  // one sincos
    if (Z == 0.0) return {1.0, 0.0};
    if (Z == 1.0) return {-1.0, 0.0};
    return {std::cos(kPi * Z), 0.0};
}
} // namespace

double PhaseKinetics::xiPrime(double sigma, double* d) const {
    const double w = m_.sigma_f - m_.sigma_s;
    const double Zs = (sigma - m_.sigma_s) / w;
    // 1/2 (1 + tanh a) written as the logistic 1 / (1 + e^-2a): the same value with one exp
    // instead of a tanh (the filters call this in every rate evaluation; tanh was about a tenth
    // of selfsense's step). e^-2a overflows to inf far below sigma_s, which gives 0 as it should.
    const double s = 1.0 / (1.0 + std::exp(-2.0 * kPi * (2.0 * Zs - 1.0)));
    if (d) *d = 4.0 * kPi * s * (1.0 - s) / w;  // = pi sech^2(pi(2Zs-1)) / w  (3.62)
    return s;
}

PhaseFractions PhaseKinetics::forward(const PhaseMemory& j, double T, double sigma) const {
    PhaseFractions f;
    const double thetaj = j.T_j - j.sigma_j / m_.CM;
    const double width = thetaj - m_.Mf;  // (Tj - Mf) sin phi - sigmaj cos phi, divided by sin phi
    double dXiP = 0;
    const double xiP = xiPrime(sigma, &dXiP);
    if (width <= kMinWidth_C) {
        // Base point at/below Mf: transformation already complete in this segment.
        f.Z = 1.0;
        f.xi = 1.0;
        f.xiS = xiP;
        f.psi3 = dXiP;
        return f;
    }
    const double theta = T - sigma / m_.CM;
    double Z = (thetaj - theta) / width;
    const bool inside = Z > 0.0 && Z < 1.0;
    Z = std::clamp(Z, 0.0, 1.0);
    const auto [c, s] = cosSinPiZ(Z, inside);
    const double g = 0.5 * (1.0 - c);
    f.Z = Z;
    f.xi = j.xi_j + (1.0 - j.xi_j) * g;
    f.xiS = j.xiS_j + (xiP - j.xiS_j) * g;
    // dZ/dT = -1/width, dZ/dsigma = 1/(CM width)  (A.3 divided by sin phi)
    const double dZdT = inside ? -1.0 / width : 0.0;
    const double dZdS = inside ? 1.0 / (m_.CM * width) : 0.0;
    f.dZdT = dZdT;
    f.dZdS = dZdS;
    const double dg = 0.5 * kPi * s;  // dg/dZ
    f.psi1 = (1.0 - j.xi_j) * dg * dZdS;            // 3.60
    f.psi2 = (1.0 - j.xi_j) * dg * dZdT;            // 3.60
    f.psi3 = g * dXiP + (xiP - j.xiS_j) * dg * dZdS;  // 3.62 (with A.11's missing g restored: slip 4)
    f.psi4 = (xiP - j.xiS_j) * dg * dZdT;           // 3.62
    return f;
}

PhaseFractions PhaseKinetics::reverse(const PhaseMemory& j, double T, double sigma) const {
    PhaseFractions f;
    const double thetaj = j.T_j - j.sigma_j / m_.CA;
    const double width = m_.Af - thetaj;  // (Af - Tj) sin phi + sigmaj cos phi, over sin phi (A.14)
    if (width <= kMinWidth_C) {
        f.Z = 1.0;
        return f;  // fully austenitic: xi = xiS = 0
    }
    const double theta = T - sigma / m_.CA;
    double Z = (theta - thetaj) / width;
    const bool inside = Z > 0.0 && Z < 1.0;
    Z = std::clamp(Z, 0.0, 1.0);
    const auto [c, s] = cosSinPiZ(Z, inside);
    f.Z = Z;
    f.xi = 0.5 * j.xi_j * (1.0 + c);
    f.xiS = 0.5 * j.xiS_j * (1.0 + c);
    const double dZdT = inside ? 1.0 / width : 0.0;
    const double dZdS = inside ? -1.0 / (m_.CA * width) : 0.0;
    f.dZdT = dZdT;
    f.dZdS = dZdS;
    const double dh = -0.5 * kPi * s;  // d/dZ of 1/2 (1 + cos pi Z)
    f.psi1 = j.xi_j * dh * dZdS;    // 3.64
    f.psi2 = j.xi_j * dh * dZdT;    // 3.64
    f.psi3 = j.xiS_j * dh * dZdS;   // 3.66
    f.psi4 = j.xiS_j * dh * dZdT;   // 3.66
    return f;
}

} // namespace sma
