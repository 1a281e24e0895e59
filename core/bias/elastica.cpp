#include "bias/elastica.h"

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sma {
namespace {

// State layout: the shape (theta, x, y, d) followed by its alpha- and F-sensitivities.
enum : int { TH, X, Y, D, TH_A, X_A, Y_A, D_A, TH_F, X_F, Y_F, D_F, N_STATE };
using State = Eigen::Matrix<double, N_STATE, 1>;

struct Rhs {
    double invEI, F, M0, sinA, cosA;

    State operator()(const State& q) const {
        const double s1 = std::sin(q[TH]);
        const double c1 = std::cos(q[TH]);
        // phi = theta - alpha is the angle between the centreline and the line of action.
        const double sinPhi = s1 * cosA - c1 * sinA;
        const double cosPhi = c1 * cosA + s1 * sinA;
        State r;
        // 3.28/3.30 with M = M0 + F d; dd/ds follows from differentiating the distance formula.
        r[TH] = (M0 + F * q[D]) * invEI;
        r[X] = c1;
        r[Y] = s1;
        r[D] = -sinPhi;
        // d/dalpha of the above (the anchor stays put, the line turns about it).
        r[TH_A] = F * q[D_A] * invEI;
        r[X_A] = -s1 * q[TH_A];
        r[Y_A] = c1 * q[TH_A];
        r[D_A] = -cosPhi * (q[TH_A] - 1.0);
        // d/dF.
        r[TH_F] = (q[D] + F * q[D_F]) * invEI;
        r[X_F] = -s1 * q[TH_F];
        r[Y_F] = c1 * q[TH_F];
        r[D_F] = -cosPhi * q[TH_F];
        return r;
    }
};

} // namespace

double lineDistance_mm(const ElasticaProblem& p, double x_mm, double y_mm) {
    return (x_mm - p.anchorX_mm) * std::sin(p.lineAngle_rad) - (y_mm - p.anchorY_mm) * std::cos(p.lineAngle_rad);
}

ElasticaEnd integrateElastica(const ElasticaProblem& p, int steps, std::vector<ElasticaPoint>* shape) {
    if (steps < 1)
        throw std::invalid_argument("integrateElastica: steps must be >= 1 (got " + std::to_string(steps) + ")");
    if (!(p.length_mm > 0.0) || !(p.EI_Nmm2 > 0.0))
        throw std::invalid_argument("integrateElastica: length_mm and EI_Nmm2 must be positive");

    const double sinA = std::sin(p.lineAngle_rad);
    const double cosA = std::cos(p.lineAngle_rad);
    const Rhs f{1.0 / p.EI_Nmm2, p.force_N, p.moment_Nmm, sinA, cosA};

    State q = State::Zero();
    q[D] = -p.anchorX_mm * sinA + p.anchorY_mm * cosA; // distance of the clamp point (0, 0)
    q[D_A] = -p.anchorX_mm * cosA - p.anchorY_mm * sinA;

    const double h = p.length_mm / steps;
    if (shape) {
        shape->reserve(shape->size() + static_cast<std::size_t>(steps) + 1);
        shape->push_back({0.0, 0.0, 0.0, 0.0});
    }
    for (int i = 0; i < steps; ++i) {
        const State k1 = f(q);
        const State k2 = f(q + 0.5 * h * k1);
        const State k3 = f(q + 0.5 * h * k2);
        const State k4 = f(q + h * k3);
        q += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if (shape)
            shape->push_back({h * (i + 1), q[X], q[Y], q[TH]});
    }
    return {q[TH], q[X], q[Y], q[D], q[TH_A], q[X_A], q[Y_A], q[D_A], q[TH_F], q[X_F], q[Y_F], q[D_F]};
}

} // namespace sma
