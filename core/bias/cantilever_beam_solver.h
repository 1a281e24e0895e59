#pragma once
// The large-deflection solution of the wire-bent cantilever for one wire tension (thesis 3.5.1.2,
// 3.28-3.33 with the corrected 3.32, docs/thesis-errata.md slip 19 and "Beam geometry").
//
// Coordinates: the sheet is clamped at the origin along +x; the wire lies on the +y side, so the beam
// bends towards +y and tipY_mm is the sideways deflection the laser reads (before zeroing, 4.1).
// The first beamLength - wireSpan mm stay straight; the span is an elastica clamped at
// x0 = beamLength - wireSpan. The wire runs straight from C = (x0, e) (the offset at the span's root)
// to D = tip + e n(theta_tip), n = (-sin theta, cos theta) the local normal, so its length is
//     L_w = |D - C|,  (D - C)_x = x2 - x1 + e (sin theta1 - sin theta2),
//                     (D - C)_y = y2 - y1 - e (cos theta1 - cos theta2)        (3.32, corrected).
// The moment at a span point is F times its distance to that line (3.29/3.30); the unknown is the
// wire angle alpha, found by Newton shooting until D lies on the line.
#include <cmath>
#include <vector>

#include "bias/beam_geometry.h"
#include "bias/elastica.h"

namespace sma {

struct BeamSolveOptions {
    int steps = 200;                 // RK4 steps over the span (see solveBeam for the accuracy)
    bool withShape = false;          // fill ElasticaSolution::shape
    double alphaGuess_rad = NAN;     // NaN: continuation from the unloaded beam
};

struct ElasticaSolution {
    double force_N = 0;           // wire tension F = sigma A
    double alpha_rad = 0;         // wire direction (angle of D - C)
    double tipX_mm = 0;           // free end of the centreline, sheet coordinates
    double tipY_mm = 0;           // sideways deflection of the free end
    double tipSlope_rad = 0;      // theta at the free end (= 2 alpha: the bent span is symmetric)
    double wireLength_mm = 0;     // L_w of 3.32
    double dAlpha_dF = 0;         // rad/N
    double dTipY_dF = 0;          // mm/N
    double dWireLength_dF = 0;    // mm/N
    double wireStartX_mm = 0, wireStartY_mm = 0; // C
    double wireEndX_mm = 0, wireEndY_mm = 0;     // D
    int newtonIterations = 0;
    std::vector<ElasticaPoint> shape; // whole sheet, clamp to free end (only with withShape)
};

// Solves for tension force_N >= 0. Throws std::invalid_argument for a bad geometry (naming the
// field) or a negative/non-finite force, std::runtime_error if the shooting does not converge.
// RK4 error falls as steps^-4: measured against 1600 steps, the tip and the wire shortening
// L_span - L_w are within ~6e-9 (200 steps), ~3e-8 (128) and ~1e-7 (100) relative up to 0.97 of the
// buckling load. Newton stops when its step is below 1e-9 rad and applies that last step to the end
// state through the sensitivities, so the result is a smooth function of F.
ElasticaSolution solveBeam(const BeamGeometry& g, double force_N, const BeamSolveOptions& options = {});

} // namespace sma
