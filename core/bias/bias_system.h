#pragma once
// The mechanical bias the wire works against (thesis 3.5.1): it closes the
// constitutive law by tying the wire strain to the wire stress, eps = Psi(sigma),
// and maps the stress to the displacement the laser sensor sees.
//
// Conventions (units mm, MPa):
//  * strain(sigma) is the wire strain relative to its unstretched length
//    (3.20/3.21 for the spring, 3.33 for the beam; see docs/thesis-errata.md slip 20).
//  * dStrainDSigma is A1 = dPsi/dsigma of 3.35 (negative for both systems: the
//    wire shortens as it pulls harder).
//  * displacement(sigma) is the absolute deflection of the system at that stress
//    (spring stretch sigma*A/Ks by 3.19; beam tip deflection by 3.30-3.32). A
//    recording holds displacement(sigma) - displacement(sigma_start): the laser is
//    zeroed at the start (4.1).
//  * unstretchedLength_mm is the L0 of 3.44 (R = rho L0 (1 + eps) / A);
//    wireLength_mm is the length that exchanges heat (A_surf, V_m of 2.39).
#include <limits>
#include <memory>
#include <string>

namespace sma {

class TabulatedCurve;

class BiasSystem {
public:
    virtual ~BiasSystem() = default;
    virtual std::string name() const = 0;           // "spring" or "beam"
    virtual double strain(double sigma_MPa) const = 0;
    virtual double dStrainDSigma(double sigma_MPa) const = 0;   // per MPa
    virtual double displacement_mm(double sigma_MPa) const = 0;
    virtual double dDisplacementDSigma(double sigma_MPa) const = 0; // mm per MPa
    // strain(sigma) and, in dStrain, dStrainDSigma(sigma) in one lookup (the filters need both at
    // the same stress; a tabulated bias shares the table search).
    virtual double strainWithSlope(double sigma_MPa, double& dStrain) const {
        dStrain = dStrainDSigma(sigma_MPa);
        return strain(sigma_MPa);
    }
    // An upper bound on |d2 strain / d sigma2| (per MPa^2) over [lo, hi] (lo <= hi): 0 for an
    // affine bias, infinity when unknown. A Newton solve on the constitutive law uses it to tell
    // when a step has landed within its tolerance without a confirming evaluation.
    virtual double strainCurvatureBound(double lo_MPa, double hi_MPa) const;
    // The strain and displacement curves as tables, when the bias is tabulated (the beam): the
    // model then evaluates them inline instead of through the virtual calls above. They must give
    // exactly what strain()/dStrainDSigma() and displacement_mm()/dDisplacementDSigma() give.
    virtual const TabulatedCurve* strainCurve() const { return nullptr; }
    virtual const TabulatedCurve* displacementCurve() const { return nullptr; }
    // True when strain and displacement are affine in sigma (the spring): the constitutive
    // manifold is then linear in sigma outside the transformation strips.
    virtual bool isLinear() const { return false; }
    virtual double wireLength_mm() const = 0;
    virtual double unstretchedLength_mm() const = 0;
    virtual std::unique_ptr<BiasSystem> clone() const = 0;
};

inline double BiasSystem::strainCurvatureBound(double, double) const {
    return isLinear() ? 0.0 : std::numeric_limits<double>::infinity();
}

} // namespace sma
