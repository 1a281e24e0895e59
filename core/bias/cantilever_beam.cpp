#include "bias/cantilever_beam.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "bias/cantilever_beam_linear.h"

namespace sma {
namespace {

void requireOption(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("CantileverBeam: " + what);
}

} // namespace

CantileverBeam::CantileverBeam(const BeamGeometry& geometry, double wireDiameter_mm, double prestrain,
                               const CantileverBeamOptions& options)
    : geometry_(geometry) {
    validate(geometry);
    requireOption(wireDiameter_mm > 0.0 && std::isfinite(wireDiameter_mm),
                  "wireDiameter_mm must be positive and finite (got " + std::to_string(wireDiameter_mm) + ")");
    requireOption(prestrain > -1.0 && std::isfinite(prestrain),
                  "prestrain must be finite and > -1 (got " + std::to_string(prestrain) + ")");
    requireOption(options.gridStep_MPa > 0.0 && std::isfinite(options.gridStep_MPa),
                  "options.gridStep_MPa must be positive (got " + std::to_string(options.gridStep_MPa) + ")");
    requireOption(options.limitFraction > 0.0 && options.limitFraction < 1.0,
                  "options.limitFraction must be in (0, 1) (got " + std::to_string(options.limitFraction) + ")");
    requireOption(options.elasticaSteps >= 8,
                  "options.elasticaSteps must be >= 8 (got " + std::to_string(options.elasticaSteps) + ")");

    area_ = std::numbers::pi * wireDiameter_mm * wireDiameter_mm / 4.0;
    prestrain_ = prestrain;
    elasticaSteps_ = options.elasticaSteps;

    auto table = std::make_shared<Table>();
    table->limit = options.limitFraction * buckleStress_MPa();
    const int n = std::max(2, static_cast<int>(std::ceil(table->limit / options.gridStep_MPa)));
    requireOption(n <= 1000000, "options.gridStep_MPa is too small for the tabulated range");
    table->step = table->limit / n;
    const std::size_t nodes = static_cast<std::size_t>(n) + 1;
    std::vector<double> strain(nodes), dStrain(nodes), tip(nodes), dTip(nodes);

    // 3.33: eps = L_w (1 + eps0) / L0 - 1 with L0 the mounted length (the span), chain rule dF = A dsigma.
    const double strainScale = (1.0 + prestrain_) / geometry_.wireSpan_mm;
    const double dF = table->step * area_;
    BeamSolveOptions solveOptions;
    solveOptions.steps = elasticaSteps_;
    // Continuation: predict alpha at the next stress by extrapolating the cubic Hermite through the
    // previous two solutions (alpha and its exact slope), so a single integration usually converges.
    double alphaPrev2 = 0, slopePrev2 = 0, alphaPrev = 0, slopePrev = 0;
    for (int i = 0; i <= n; ++i) {
        if (i == 0)
            solveOptions.alphaGuess_rad = 0.0;
        else if (i == 1)
            solveOptions.alphaGuess_rad = alphaPrev + slopePrev * dF;
        else
            solveOptions.alphaGuess_rad = 5.0 * alphaPrev2 + 2.0 * dF * slopePrev2 - 4.0 * alphaPrev + 4.0 * dF * slopePrev;
        const ElasticaSolution s = solveBeam(geometry_, i * dF, solveOptions);
        alphaPrev2 = alphaPrev;
        slopePrev2 = slopePrev;
        alphaPrev = s.alpha_rad;
        slopePrev = s.dAlpha_dF;
        const std::size_t k = static_cast<std::size_t>(i);
        strain[k] = s.wireLength_mm * strainScale - 1.0;
        dStrain[k] = s.dWireLength_dF * strainScale * area_;
        tip[k] = s.tipY_mm;
        dTip[k] = s.dTipY_dF * area_;
    }
    strain.front() = prestrain_; // exact: the unloaded wire spans L0 (removes rounding)
    tip.front() = 0.0;
    table->strain = TabulatedCurve(table->step, table->limit, strain, dStrain);
    table->tip = TabulatedCurve(table->step, table->limit, tip, dTip);
    table_ = std::move(table);
}

double CantileverBeam::buckleLoad_N() const { return beamBuckleLoad_N(geometry_); }
double CantileverBeam::tableLimit_MPa() const { return table_->limit; }
double CantileverBeam::tableStep_MPa() const { return table_->step; }

ElasticaSolution CantileverBeam::solve(double sigma_MPa, bool withShape) const {
    BeamSolveOptions o;
    o.steps = elasticaSteps_;
    o.withShape = withShape;
    return solveBeam(geometry_, sigma_MPa * area_, o);
}

double CantileverBeam::strain(double s) const { return table_->strain(s); }
double CantileverBeam::dStrainDSigma(double s) const {
    double d;
    table_->strain(s, d);
    return d;
}
double CantileverBeam::strainWithSlope(double s, double& dStrain) const { return table_->strain(s, dStrain); }
double CantileverBeam::displacement_mm(double s) const { return table_->tip(s); }
double CantileverBeam::dDisplacementDSigma(double s) const {
    double d;
    table_->tip(s, d);
    return d;
}
double CantileverBeam::strainCurvatureBound(double lo, double hi) const { return table_->strain.curvatureBound(lo, hi); }

} // namespace sma
