#pragma once
// Phase kinetics for arbitrary thermo-mechanical loading (Bekker & Brinson; thesis
// 2.6.2.2, Eqs. 2.20-2.36, 3.59-3.67, Appendix A), written in the reduced temperature
// theta = T - sigma / C (divide A.2 and A.14 by sin(phi), tan(phi) = C):
//   forward: Z^M = (thetaj - theta) / (thetaj - Mf)                      (A.2)
//            xi  = xij + 1/2 (1 - xij)(1 - cos pi Z^M)                    (2.22)
//            xiS = xiSj + 1/2 (xi'(sigma) - xiSj)(1 - cos pi Z^M)         (2.23/A.7)
//            xi' = 1/2 (1 + tanh(pi (2 Z^sigma - 1))), Z^sigma = (sigma - sigma_s)/(sigma_f - sigma_s)
//              (the centred form that 3.62/5.22 differentiate: docs/thesis-errata.md slip 3)
//   reverse: Z^A = (theta - thetaj) / (Af - thetaj)                       (A.14, slip 5)
//            xi  = 1/2 xij (1 + cos pi Z^A),  xiS = 1/2 xiSj (1 + cos pi Z^A)   (2.27-2.28)
//   passive: xi = xij, xiS = xiSj                                         (2.31-2.32)
// Z is clipped to [0, 1]; psi1..psi4 (2.35-2.36) are the exact sigma/T derivatives of
// these closed forms (so 3.59's sign and factor slips, 2 and 4, do not arise).
#include "model/material_params.h"
#include "model/phase_diagram.h"

namespace sma {

// Memory parameters of the current segment (2.6.2.2): the state where it began.
// rhoj is the resistivity there, used by the modified resistivity model (6.35-6.36).
struct PhaseMemory {
    double sigma_j = 0, T_j = 0, xi_j = 1, xiS_j = 0, rho_j = 0;
};

struct PhaseFractions {
    double xi = 0, xiS = 0;
    double psi1 = 0, psi2 = 0, psi3 = 0, psi4 = 0;  // dxi/dsigma, dxi/dT, dxiS/dsigma, dxiS/dT
    double Z = 0;                                   // normalised distance of the active zone
    double dZdT = 0, dZdS = 0;                      // grad Z inside the zone (A.3 over sin phi), else 0
};

class PhaseKinetics {
public:
    explicit PhaseKinetics(const SmaMaterial& m) : m_(m) {}

    // Fractions and their derivatives at (T, sigma) for a zone status and segment memory.
    // Inline: most calls are for a passive point (2.31-2.34, 3.67: the segment's constants),
    // which then costs a copy instead of a call (docs/decisions.md, 56).
    PhaseFractions evaluate(Transformation status, const PhaseMemory& mem, double T, double sigma) const {
        if (status == Transformation::Forward) return forward(mem, T, sigma);
        if (status == Transformation::Reverse) return reverse(mem, T, sigma);
        PhaseFractions f;
        f.xi = mem.xi_j;
        f.xiS = mem.xiS_j;
        return f;
    }

    PhaseFractions forward(const PhaseMemory& mem, double T, double sigma) const;
    PhaseFractions reverse(const PhaseMemory& mem, double T, double sigma) const;
    // Target stress-induced fraction xi'(sigma) and its derivative.
    double xiPrime(double sigma, double* dXiPrime_dSigma = nullptr) const;

    const SmaMaterial& material() const { return m_; }

private:
    SmaMaterial m_;
};

} // namespace sma
