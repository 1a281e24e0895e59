#pragma once
// Large-deflection (inextensible Euler-Bernoulli) elastica of a cantilever, thesis 3.28-3.31:
//     dtheta/ds = M(s)/EI,   dx/ds = cos theta,   dy/ds = sin theta,   theta = x = y = 0 at s = 0.
// The load is a force of magnitude F along a fixed straight line of action (the SMA wire) plus an
// optional constant moment M0, so M(s) = M0 + F d(s), d(s) being the signed perpendicular distance
// from the centreline point (x, y) to the line. Carrying d as a state (dd/ds = -sin(theta - alpha))
// makes this an initial value problem for a given line; the beam solver shoots on the line angle.
//
// Along with the shape the integrator carries the forward sensitivities with respect to the line
// angle alpha (the line turning about its anchor point) and the force F, so the shooting can use
// Newton's method and the table can hold exact slopes (no finite differences).
//
// Units: mm, N, N*mm, N*mm^2, rad.
#include <vector>

namespace sma {

struct ElasticaProblem {
    double length_mm = 0.0;     // clamped at s = 0, free end at s = length
    double EI_Nmm2 = 0.0;       // flexural rigidity
    double force_N = 0.0;       // F: tension of the line load (>= 0 pulls the free end along -u)
    double lineAngle_rad = 0.0; // alpha: direction u = (cos alpha, sin alpha) of the line of action
    double anchorX_mm = 0.0;    // a point of the line; alpha turns the line about it
    double anchorY_mm = 0.0;
    double moment_Nmm = 0.0;    // M0, constant along the length (counter-clockwise positive)
};

// Signed distance from (x, y) to the line: d = (x - ax) sin alpha - (y - ay) cos alpha, i.e. positive
// when the line lies on the +y side of the point for alpha = 0. A positive F d bends the beam towards
// the line (positive curvature).
double lineDistance_mm(const ElasticaProblem& p, double x_mm, double y_mm);

struct ElasticaPoint {
    double s_mm, x_mm, y_mm, theta_rad;
};

// State at the free end and its sensitivities (suffix _a: d/dalpha, _F: d/dF).
struct ElasticaEnd {
    double theta_rad, x_mm, y_mm, d_mm;
    double theta_a, x_a, y_a, d_a;
    double theta_F, x_F, y_F, d_F;
};

// Classical RK4 over s with `steps` equal steps (the right-hand side is smooth and the step count
// is fixed, so the result is a smooth function of the inputs, as Newton's method wants). When `shape`
// is given it receives steps + 1 points (appended; the vector is not cleared).
ElasticaEnd integrateElastica(const ElasticaProblem& p, int steps, std::vector<ElasticaPoint>* shape = nullptr);

} // namespace sma
