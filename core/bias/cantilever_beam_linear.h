#pragma once
// Small-deflection formulas for the wire-bent cantilever: reference values for the elastica solver
// and for readers who want the physics in one line. All take the wire tension F in N.
//
// Beam-column derivation (docs/thesis-errata.md "Beam geometry"): take the span (length L, clamped at x = 0)
// with the wire anchored at (0, e) and running at a small angle alpha. The moment at x is F times the
// distance to the wire, d = e + alpha x - y (linearised), so with k^2 = F/EI
//     y'' = k^2 (e + alpha x - y),  y(0) = y'(0) = 0   =>   y = e (1 - cos kx) + alpha (x - sin(kx)/k).
// The wire must end on the tip offset: d(L) = e cos(theta_L - alpha) ~ e, i.e. y(L) = alpha L, which
// gives alpha = e k tan(kL/2) and
//     tip = alpha L = e k L tan(kL/2).
// For kL -> 0 this is the plain F e L^2 / (2 EI) (a uniform moment F e); it blows up at kL = pi, the
// Euler load pi^2 EI / L^2 of the span (symmetric, pinned-pinned-like mode: tip slope = 2 alpha).
// The wire shortens by 2 e alpha to first order (the offsets turn by alpha each), so
//     d eps / d sigma at 0 = -(1 + eps0) A e^2 / EI       (3.33 with L_w = L0 - F e^2 L / EI).
#include <cmath>
#include <numbers>

#include "bias/beam_geometry.h"

namespace sma {

// Euler buckling load of the span, pi^2 EI / L^2 (N).
inline double beamBuckleLoad_N(const BeamGeometry& g) {
    return std::numbers::pi * std::numbers::pi * g.EI_Nmm2 / (g.wireSpan_mm * g.wireSpan_mm);
}

// Plain linear theory: uniform moment F e over the span, no axial compression (mm).
inline double linearTip_mm(const BeamGeometry& g, double force_N) {
    return force_N * g.offset_mm * g.wireSpan_mm * g.wireSpan_mm / (2.0 * g.EI_Nmm2);
}

// Wire angle of the linear beam-column, alpha = e k tan(kL/2) (rad).
inline double beamColumnWireAngle_rad(const BeamGeometry& g, double force_N) {
    if (force_N <= 0.0) return force_N * g.offset_mm * g.wireSpan_mm / (2.0 * g.EI_Nmm2);
    const double k = std::sqrt(force_N / g.EI_Nmm2);
    return g.offset_mm * k * std::tan(0.5 * k * g.wireSpan_mm);
}

// Linear beam-column tip deflection e k L tan(kL/2) (mm); valid below the buckling load.
inline double beamColumnTip_mm(const BeamGeometry& g, double force_N) {
    return beamColumnWireAngle_rad(g, force_N) * g.wireSpan_mm;
}

// Slope of the wire strain at zero load, -(1 + eps0) A e^2 / EI (per MPa).
inline double zeroLoadStrainSlope_perMPa(const BeamGeometry& g, double wireArea_mm2, double prestrain) {
    return -(1.0 + prestrain) * wireArea_mm2 * g.offset_mm * g.offset_mm / g.EI_Nmm2;
}

} // namespace sma
