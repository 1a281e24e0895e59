#include "bias/cantilever_beam_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bias/cantilever_beam_linear.h"

namespace sma {
namespace {

// One Newton solve for alpha starting at `alpha`. Returns the end state corrected to the converged
// alpha (first order in the last, tiny, Newton step) and the residual's sensitivities there.
struct Shot {
    ElasticaEnd end;
    double alpha, gA, gF;
    int iterations;
};

Shot shoot(const BeamGeometry& g, double F, double alpha, int steps) {
    const double e = g.offset_mm;
    ElasticaProblem p;
    p.length_mm = g.wireSpan_mm;
    p.EI_Nmm2 = g.EI_Nmm2;
    p.force_N = F;
    p.anchorX_mm = 0.0; // the wire's offset point at the span root, span coordinates
    p.anchorY_mm = e;
    constexpr int maxIterations = 60;
    // Newton on the closure residual r(alpha) = signed distance of the tip offset point D from the
    // wire line = d(L) - e cos(theta_L - alpha): zero when the line through C at angle alpha hits D.
    for (int it = 1; it <= maxIterations; ++it) {
        p.lineAngle_rad = alpha;
        ElasticaEnd q = integrateElastica(p, steps);
        const double phi = q.theta_rad - alpha;
        const double r = q.d_mm - e * std::cos(phi);
        const double rA = q.d_a + e * std::sin(phi) * (q.theta_a - 1.0);
        const double rF = q.d_F + e * std::sin(phi) * q.theta_F;
        if (!(std::abs(rA) > 0.0) || !std::isfinite(r))
            break;
        double step = -r / rA;
        if (std::abs(step) < 1e-9) {
            // Converged: the remaining error is O(step^2). Move the end state along the sensitivities.
            q.theta_rad += q.theta_a * step;
            q.x_mm += q.x_a * step;
            q.y_mm += q.y_a * step;
            q.d_mm += q.d_a * step;
            return {q, alpha + step, rA, rF, it};
        }
        step = std::clamp(step, -0.1, 0.1); // keep far guesses from jumping to another branch
        alpha += step;
    }
    throw std::runtime_error("solveBeam: shooting on the wire angle did not converge for F = " + std::to_string(F) +
                             " N (buckling load " + std::to_string(beamBuckleLoad_N(g)) + " N)");
}

} // namespace

ElasticaSolution solveBeam(const BeamGeometry& g, double force_N, const BeamSolveOptions& options) {
    validate(g);
    if (!(force_N >= 0.0) || !std::isfinite(force_N))
        throw std::invalid_argument("solveBeam: force_N must be finite and >= 0 (got " + std::to_string(force_N) + ")");
    if (options.steps < 8)
        throw std::invalid_argument("solveBeam: options.steps must be >= 8 (got " + std::to_string(options.steps) +
                                    ")");

    const double e = g.offset_mm;
    Shot s{};
    if (std::isfinite(options.alphaGuess_rad)) {
        s = shoot(g, force_N, options.alphaGuess_rad, options.steps);
    } else {
        // Continuation from the straight beam in steps of at most a tenth of the buckling load, each
        // started from a first-order predictor (alpha' from the previous solution).
        const int n = std::max(1, static_cast<int>(std::ceil(force_N / (0.1 * beamBuckleLoad_N(g)))));
        double alpha = 0.0, dAlpha = e * g.wireSpan_mm / (2.0 * g.EI_Nmm2), F = 0.0;
        for (int i = 1; i <= n; ++i) {
            const double Fi = force_N * i / n;
            s = shoot(g, Fi, alpha + dAlpha * (Fi - F), options.steps);
            alpha = s.alpha;
            dAlpha = -s.gF / s.gA;
            F = Fi;
        }
    }

    const ElasticaEnd& q = s.end;
    ElasticaSolution out;
    out.force_N = force_N;
    out.alpha_rad = s.alpha;
    out.newtonIterations = s.iterations;
    out.dAlpha_dF = -s.gF / s.gA; // implicit function theorem on r(alpha, F) = 0

    const double x0 = g.beamLength_mm - g.wireSpan_mm;
    const double sinT = std::sin(q.theta_rad), cosT = std::cos(q.theta_rad);
    out.tipX_mm = x0 + q.x_mm;
    out.tipY_mm = q.y_mm;
    out.tipSlope_rad = q.theta_rad;
    out.wireStartX_mm = x0; // C: beam point (x0, 0) offset by e along the normal (0, 1)
    out.wireStartY_mm = e;
    out.wireEndX_mm = out.tipX_mm - e * sinT; // D: tip offset by e along (-sin theta, cos theta)
    out.wireEndY_mm = out.tipY_mm + e * cosT;
    const double wx = out.wireEndX_mm - out.wireStartX_mm; // = x2 - x1 + e (sin th1 - sin th2), th1 = 0
    const double wy = out.wireEndY_mm - out.wireStartY_mm; // = y2 - y1 - e (cos th1 - cos th2)
    out.wireLength_mm = std::hypot(wx, wy);

    // Total derivatives along the solution branch: d/dF = d/dF|alpha + dalpha/dF d/dalpha.
    const double a = out.dAlpha_dF;
    const double dTheta = q.theta_F + q.theta_a * a;
    const double dX = q.x_F + q.x_a * a;
    const double dY = q.y_F + q.y_a * a;
    out.dTipY_dF = dY;
    const double dDx = dX - e * cosT * dTheta;
    const double dDy = dY - e * sinT * dTheta;
    out.dWireLength_dF = (wx * dDx + wy * dDy) / out.wireLength_mm;

    if (options.withShape) {
        ElasticaProblem p{g.wireSpan_mm, g.EI_Nmm2, force_N, s.alpha, 0.0, e, 0.0};
        std::vector<ElasticaPoint> span;
        integrateElastica(p, options.steps, &span);
        out.shape.reserve(span.size() + 1);
        if (x0 > 0.0) out.shape.push_back({0.0, 0.0, 0.0, 0.0}); // the straight, moment-free root
        for (const ElasticaPoint& pt : span)
            out.shape.push_back({pt.s_mm + x0, pt.x_mm + x0, pt.y_mm, pt.theta_rad});
    }
    return out;
}

} // namespace sma
