#pragma once
// Geometry of the SMA-wire-actuated cantilever (thesis 3.3(b), 4.4.1, Table 3.3; docs/thesis-errata.md
// "Beam geometry"). The sheet is clamped at one end; the wire, on rigid offsets, spans the last
// wireSpan_mm of it and ends at the free end. The first beamLength - wireSpan mm carry no moment (the
// wire's pull on the two offsets cancels there), so the span bends like a cantilever of length
// wireSpan_mm clamped where the wire starts.
#include <cmath>
#include <stdexcept>
#include <string>

namespace sma {

// Default-constructed = the thesis rig: Table 3.3 and 4.4.1 (acrylic, E = 1.209 GPa, 1.4 x 10 mm,
// EI = 2764.58 N mm^2, 100 mm sheet, 90 mm wire span, 2 mm offsets).
struct BeamGeometry {
    double E_MPa = 1209.0;        // Young's modulus of the sheet (informational: EI_Nmm2 is what is used)
    double thickness_mm = 1.4;    // h (informational)
    double width_mm = 10.0;       // b (informational)
    double EI_Nmm2 = 2764.58;     // flexural rigidity; E b h^3 / 12 is a cross-check, not a substitute
    double beamLength_mm = 100.0; // clamp to free end
    double wireSpan_mm = 90.0;    // mounted wire length = span it covers, ending at the free end
    double offset_mm = 2.0;       // e: rigid offset of the wire from the neutral axis (3.30 e_y)
};

inline BeamGeometry thesisBeamGeometry() { return BeamGeometry{}; }

// E b h^3 / 12 in N mm^2 (the rectangular section's rigidity), for cross-checking EI_Nmm2.
inline double sectionRigidity_Nmm2(const BeamGeometry& g) {
    return g.E_MPa * g.width_mm * g.thickness_mm * g.thickness_mm * g.thickness_mm / 12.0;
}

// Throws std::invalid_argument naming the first bad field. EI, the lengths and the offset must be
// positive and finite and the wire span must fit on the beam; E, thickness and width may be 0 (not
// given) but not negative or non-finite.
inline void validate(const BeamGeometry& g) {
    auto positive = [](double v, const char* field) {
        if (!(v > 0.0) || !std::isfinite(v))
            throw std::invalid_argument(std::string("BeamGeometry.") + field + " must be positive and finite (got " +
                                        std::to_string(v) + ")");
    };
    auto nonNegative = [](double v, const char* field) {
        if (!(v >= 0.0) || !std::isfinite(v))
            throw std::invalid_argument(std::string("BeamGeometry.") + field +
                                        " must be >= 0 and finite, 0 meaning not given (got " + std::to_string(v) +
                                        ")");
    };
    positive(g.EI_Nmm2, "EI_Nmm2");
    positive(g.beamLength_mm, "beamLength_mm");
    positive(g.wireSpan_mm, "wireSpan_mm");
    positive(g.offset_mm, "offset_mm");
    nonNegative(g.E_MPa, "E_MPa");
    nonNegative(g.thickness_mm, "thickness_mm");
    nonNegative(g.width_mm, "width_mm");
    if (g.wireSpan_mm > g.beamLength_mm)
        throw std::invalid_argument("BeamGeometry.wireSpan_mm (" + std::to_string(g.wireSpan_mm) +
                                    ") must not exceed beamLength_mm (" + std::to_string(g.beamLength_mm) + ")");
}

} // namespace sma
