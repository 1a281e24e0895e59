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
    // Inline, with classify: every sigma point of the filters classifies its zone each step.
    bool inForwardStrip(double T, double sigma) const {  // f_L1 <= 0 and f_L2 >= 0
        const double fL1 = sigma - (T - m_.Mf) * CM_;
        const double fL2 = sigma - (T - m_.Ms) * CM_;
        return fL1 <= 0 && fL2 >= 0;
    }
    bool inReverseStrip(double T, double sigma) const {  // f_L3 <= 0 and f_L4 >= 0
        const double fL3 = sigma - (T - m_.As) * CA_;
        const double fL4 = sigma - (T - m_.Af) * CA_;
        return fL3 <= 0 && fL4 >= 0;
    }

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
    Transformation classify(double T, double sigma, double netPower_W) const {
        return algorithm_ == ZoneAlgorithm::Overlapped ? classifyOverlapped(T, sigma, netPower_W)
                                                       : classifySeparated(T, sigma, netPower_W);
    }
    Transformation classifySeparated(double T, double sigma, double P) const {
        // 2.7.1 picks the strip by position; 2.7.2 (a)/(b) activates it by the sign of dT/dt.
        if (inReverseStrip(T, sigma)) return P > 0 ? Transformation::Reverse : Transformation::Passive;
        if (inForwardStrip(T, sigma)) return P < 0 ? Transformation::Forward : Transformation::Passive;
        return Transformation::Passive;
    }
    Transformation classifyOverlapped(double T, double sigma, double P) const {
        // 6.2.1 case 1 (reverse strip f_L3/f_L4 - slip 12 - and heating), case 2 (forward strip
        // f_L1/f_L2 and cooling), case 3 otherwise. A point in the common area is reverse while
        // heating and forward while cooling.
        if (P > 0 && inReverseStrip(T, sigma)) return Transformation::Reverse;
        if (P < 0 && inForwardStrip(T, sigma)) return Transformation::Forward;
        return Transformation::Passive;
    }

    const SmaMaterial& material() const { return m_; }

private:
    SmaMaterial m_;
    double CM_, CA_;
    ZoneAlgorithm algorithm_;
};

} // namespace sma
