#include "bias/cantilever_beam.h"

#include <algorithm>
#include <cmath>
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
    table->nodes.resize(static_cast<std::size_t>(n) + 1);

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
        Node& node = table->nodes[static_cast<std::size_t>(i)];
        node.strain = s.wireLength_mm * strainScale - 1.0;
        node.dStrain = s.dWireLength_dF * strainScale * area_;
        node.tip = s.tipY_mm;
        node.dTip = s.dTipY_dF * area_;
    }
    table->nodes.front().strain = prestrain_; // exact: the unloaded wire spans L0 (removes rounding)
    table->nodes.front().tip = 0.0;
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

double CantileverBeam::interpolate(double sigma, double Node::*value, double Node::*slope, bool derivative) const {
    const Table& t = *table_;
    // Linear continuation outside the table (also passes NaN through: comparisons are false).
    if (!(sigma >= 0.0)) {
        const Node& a = t.nodes.front();
        return derivative ? a.*slope : a.*value + a.*slope * sigma;
    }
    if (sigma >= t.limit) {
        const Node& b = t.nodes.back();
        return derivative ? b.*slope : b.*value + b.*slope * (sigma - t.limit);
    }
    const double u = sigma / t.step;
    std::size_t i = static_cast<std::size_t>(u);
    if (i >= t.nodes.size() - 1) i = t.nodes.size() - 2;
    const double x = u - static_cast<double>(i);
    const Node& a = t.nodes[i];
    const Node& b = t.nodes[i + 1];
    const double h = t.step;
    const double f0 = a.*value, f1 = b.*value, m0 = a.*slope * h, m1 = b.*slope * h;
    const double x2 = x * x, x3 = x2 * x;
    if (!derivative)
        return (2 * x3 - 3 * x2 + 1) * f0 + (x3 - 2 * x2 + x) * m0 + (-2 * x3 + 3 * x2) * f1 + (x3 - x2) * m1;
    // d/dsigma of the same cubic, so dStrainDSigma is exactly the slope of strain().
    return ((6 * x2 - 6 * x) * f0 + (3 * x2 - 4 * x + 1) * m0 + (-6 * x2 + 6 * x) * f1 + (3 * x2 - 2 * x) * m1) / h;
}

double CantileverBeam::strain(double s) const { return interpolate(s, &Node::strain, &Node::dStrain, false); }
double CantileverBeam::dStrainDSigma(double s) const { return interpolate(s, &Node::strain, &Node::dStrain, true); }
double CantileverBeam::displacement_mm(double s) const { return interpolate(s, &Node::tip, &Node::dTip, false); }
double CantileverBeam::dDisplacementDSigma(double s) const { return interpolate(s, &Node::tip, &Node::dTip, true); }

} // namespace sma
