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

    // The cubic Hermite through each pair of nodes, in the power basis of x in [0, 1]:
    //   H(x) = f0 + m0 x + (3 (f1 - f0) - 2 m0 - m1) x^2 + (2 (f0 - f1) + m0 + m1) x^3,  m = slope * step.
    const double h = table->step;
    table->invStep = 1.0 / h;
    table->segments.resize(static_cast<std::size_t>(n));
    table->curvature.resize(static_cast<std::size_t>(n));
    const auto powerBasis = [h](double f0, double s0, double f1, double s1, double* c) {
        const double m0 = s0 * h, m1 = s1 * h;
        c[0] = f0;
        c[1] = m0;
        c[2] = 3.0 * (f1 - f0) - 2.0 * m0 - m1;
        c[3] = 2.0 * (f0 - f1) + m0 + m1;
    };
    for (int i = 0; i < n; ++i) {
        const Node& a = table->nodes[static_cast<std::size_t>(i)];
        const Node& b = table->nodes[static_cast<std::size_t>(i) + 1];
        Segment& seg = table->segments[static_cast<std::size_t>(i)];
        powerBasis(a.strain, a.dStrain, b.strain, b.dStrain, seg.strain);
        powerBasis(a.tip, a.dTip, b.tip, b.dTip, seg.tip);
        // H'' = (2 c2 + 6 c3 x) / h^2 is linear in x: its largest magnitude is at an end.
        const double c2 = 2.0 * seg.strain[2], c3 = 6.0 * seg.strain[3];
        table->curvature[static_cast<std::size_t>(i)] = std::max(std::abs(c2), std::abs(c2 + c3)) / (h * h);
    }
    // Running maximum from the left, so a bound over any range is one lookup at its upper end.
    for (std::size_t i = 1; i < table->curvature.size(); ++i)
        table->curvature[i] = std::max(table->curvature[i], table->curvature[i - 1]);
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

template <bool Tip>
double CantileverBeam::lookup(double sigma, double& slope) const {
    const Table& t = *table_;
    // Linear continuation outside the table (also passes NaN through: comparisons are false).
    if (!(sigma >= 0.0)) {
        const Node& a = t.nodes.front();
        slope = Tip ? a.dTip : a.dStrain;
        return (Tip ? a.tip : a.strain) + slope * sigma;
    }
    if (sigma >= t.limit) {
        const Node& b = t.nodes.back();
        slope = Tip ? b.dTip : b.dStrain;
        return (Tip ? b.tip : b.strain) + slope * (sigma - t.limit);
    }
    const double u = sigma * t.invStep;
    std::size_t i = static_cast<std::size_t>(u);
    if (i >= t.segments.size()) i = t.segments.size() - 1;
    const double x = u - static_cast<double>(i);
    const double* c = Tip ? t.segments[i].tip : t.segments[i].strain;
    // d/dsigma of the same cubic, so dStrainDSigma is exactly the slope of strain().
    slope = (c[1] + x * (2.0 * c[2] + x * (3.0 * c[3]))) * t.invStep;
    return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}

double CantileverBeam::strain(double s) const {
    double d;
    return lookup<false>(s, d);
}
double CantileverBeam::dStrainDSigma(double s) const {
    double d;
    lookup<false>(s, d);
    return d;
}
double CantileverBeam::strainWithSlope(double s, double& dStrain) const { return lookup<false>(s, dStrain); }
double CantileverBeam::displacement_mm(double s) const {
    double d;
    return lookup<true>(s, d);
}
double CantileverBeam::dDisplacementDSigma(double s) const {
    double d;
    lookup<true>(s, d);
    return d;
}

double CantileverBeam::strainCurvatureBound(double lo, double hi) const {
    const Table& t = *table_;
    if (!(lo <= hi)) return std::numeric_limits<double>::infinity(); // NaN or a reversed range
    if (hi < 0.0 || lo >= t.limit) return 0.0;                      // wholly on a linear continuation
    const std::size_t last = t.segments.size() - 1;
    const std::size_t i = hi >= t.limit ? last : std::min(last, static_cast<std::size_t>(hi * t.invStep));
    return t.curvature[i]; // the largest over segments 0 .. i, which cover [0, hi]
}

} // namespace sma
