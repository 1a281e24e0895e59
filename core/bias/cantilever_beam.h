#pragma once
// The cantilever-beam bias system (thesis 3.3(b), 3.5.1.2, 4.4.1, Table 3.3): Psi(sigma) of 3.34 and
// Upsilon(sigma) of 3.37 from the large-deflection elastica, tabulated once and interpolated.
//
// Strain (3.33 with L0 = the mounted wire length = wire span at zero load, docs/thesis-errata.md slip 20):
//     eps(sigma) = L_w(sigma) (1 + eps0) / L_span - 1,   eps(0) = eps0,
// so the unstretched length (the L0 of 3.44) is L_span / (1 + eps0). The displacement is the tip's
// sideways deflection (the laser's reading before zeroing); 0 at sigma = 0.
//
// Hot path: the constructor solves the elastica on a uniform stress grid from 0 to a safe limit below
// the buckling stress (continuation, exact slopes from the solver's sensitivities) and strain() etc.
// evaluate a cubic Hermite interpolant in O(1) with no allocation (TabulatedCurve: each interval's
// cubic in the power basis, so a lookup is one multiply for the index and a Horner scheme - the same
// polynomial as the Hermite form up to rounding; SmaModel evaluates it inline). Outside [0, limit] the curves are
// continued linearly from the end node (isExtrapolated() says so): below 0 the wire would be slack, and
// near buckling the beam's deflection runs away, so neither is a state the rig should be in.
#include <memory>
#include <string>
#include <vector>

#include "bias/beam_geometry.h"
#include "bias/bias_system.h"
#include "bias/cantilever_beam_solver.h"
#include "bias/tabulated_curve.h"

namespace sma {

struct CantileverBeamOptions {
    double gridStep_MPa = 0.25;   // upper bound; the step is shrunk to fit the limit exactly
    double limitFraction = 0.97;  // tabulate up to this fraction of the buckling stress
    int elasticaSteps = 128;      // RK4 steps over the span: ~3e-8 relative accuracy at the limit
};

class CantileverBeam final : public BiasSystem {
public:
    // Throws std::invalid_argument naming the bad field (geometry, wireDiameter_mm, prestrain,
    // options); std::runtime_error if the elastica fails to converge on the grid.
    CantileverBeam(const BeamGeometry& geometry, double wireDiameter_mm, double prestrain,
                   const CantileverBeamOptions& options = {});

    std::string name() const override { return "beam"; }
    double strain(double sigma_MPa) const override;
    double dStrainDSigma(double sigma_MPa) const override;        // A1 of 3.35, per MPa (< 0)
    double displacement_mm(double sigma_MPa) const override;      // tip deflection, 3.37
    double dDisplacementDSigma(double sigma_MPa) const override;  // mm per MPa
    double strainWithSlope(double sigma_MPa, double& dStrain) const override;
    // A bound on the interpolant's |d2 strain / d sigma2| over [lo, hi] (per MPa^2): its exact
    // maximum over [0, hi] (the curvature grows towards buckling, so this is close to the maximum
    // over [lo, hi]); 0 wholly outside the table, where the continuation is linear.
    double strainCurvatureBound(double lo_MPa, double hi_MPa) const override;
    const TabulatedCurve* strainCurve() const override { return &table_->strain; }
    const TabulatedCurve* displacementCurve() const override { return &table_->tip; }
    double wireLength_mm() const override { return geometry_.wireSpan_mm; }
    double unstretchedLength_mm() const override { return geometry_.wireSpan_mm / (1.0 + prestrain_); }
    std::unique_ptr<BiasSystem> clone() const override { return std::make_unique<CantileverBeam>(*this); }

    const BeamGeometry& geometry() const { return geometry_; }
    double wireArea_mm2() const { return area_; }
    double prestrain() const { return prestrain_; }
    double buckleLoad_N() const;          // pi^2 EI / L_span^2
    double buckleStress_MPa() const { return buckleLoad_N() / area_; }
    double tableLimit_MPa() const;        // upper end of the tabulated range
    double tableStep_MPa() const;
    bool isExtrapolated(double sigma_MPa) const { return !(sigma_MPa >= 0.0 && sigma_MPa <= tableLimit_MPa()); }

    // Direct elastica solution at a stress (not the table; allocates when withShape).
    ElasticaSolution solve(double sigma_MPa, bool withShape = false) const;

private:
    struct Table {
        double step = 0, limit = 0;
        TabulatedCurve strain, tip; // eps(sigma) and the tip deflection, nodes at sigma = i * step
    };

    BeamGeometry geometry_;
    double area_ = 0, prestrain_ = 0;
    int elasticaSteps_ = 0;
    std::shared_ptr<const Table> table_; // immutable, shared by clones
};

} // namespace sma
