#pragma once
// The stress-temperature phase diagram (thesis 2.4, Fig. 2.5/2.9, Eqs. 2.37-2.38, 6.1).
// Each transformation strip is bounded by two parallel lines of slope C (tan phi):
//   forward  (A -> M): f_L1 = sigma - (T - Mf) CM = 0,  f_L2 = sigma - (T - Ms) CM = 0
//   reverse  (M -> A): f_L3 = sigma - (T - As) CA = 0,  f_L4 = sigma - (T - Af) CA = 0
// Dividing by the slope gives the "reduced temperature" theta = T - sigma / C, in which
// a strip is simply Mf <= thetaM <= Ms or As <= thetaA <= Af.
#include <optional>
#include <utility>

#include "model/material_params.h"

namespace sma {

enum class Transformation { Passive = 0, Reverse = 1, Forward = 2 };
const char* toString(Transformation t);

// How the active zone is found. Separated (2.7.1-2.7.2): the strips do not overlap, so
// position picks the strip and the sign of dT/dt activates it. Overlapped (6.2.1, with
// the case 1/2 line sets swapped as docs/thesis-errata.md slip 12 says): reverse is active if the
// point is in the reverse strip and heating, forward if in the forward strip and cooling.
enum class ZoneAlgorithm { Separated, Overlapped };

class PhaseDiagram {
public:
    explicit PhaseDiagram(const SmaMaterial& m);

    double thetaM(double T, double sigma) const { return T - sigma / CM_; }
    double thetaA(double T, double sigma) const { return T - sigma / CA_; }
    bool inForwardStrip(double T, double sigma) const;  // f_L1 <= 0 and f_L2 >= 0
    bool inReverseStrip(double T, double sigma) const;  // f_L3 <= 0 and f_L4 >= 0

    // Boundary lines as T(sigma), for drawing: Mf, Ms, As, Af lines.
    double lineT(double T0, double C, double sigma) const { return T0 + sigma / C; }

    // The strips overlap at zero stress when Ms > As (the DSC case of 6.2). With CA != CM the
    // lines also cross at sigma* = (Ms - As) / (1/CA - 1/CM): for Table 3.1 (CA 12, CM 10)
    // Ms and As cross at 120 MPa, above which even the "separated" set overlaps. The
    // direction-aware rule below is right in both cases.
    bool overlapsAtZeroStress() const { return m_.Ms > m_.As; }
    // Stress range (within [0, sigmaMax]) where the two strips intersect, if any.
    std::optional<std::pair<double, double>> overlapStressRange(double sigmaMax = 1000.0) const;
    // Overlapped whenever the strips intersect somewhere in [0, 1000] MPa, else Separated.
    ZoneAlgorithm algorithm() const { return algorithm_; }

    // Zone status for a point and the sign of the net heating power (dT/dt has the sign of
    // P because the effective heat capacity is positive in both active zones).
    Transformation classify(double T, double sigma, double netPower_W) const;
    Transformation classifySeparated(double T, double sigma, double netPower_W) const;
    Transformation classifyOverlapped(double T, double sigma, double netPower_W) const;

    const SmaMaterial& material() const { return m_; }

private:
    SmaMaterial m_;
    double CM_, CA_;
    ZoneAlgorithm algorithm_;
};

} // namespace sma
