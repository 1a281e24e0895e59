#include "model/phase_diagram.h"

#include <algorithm>

namespace sma {

const char* toString(Transformation t) {
    switch (t) {
    case Transformation::Passive: return "passive";
    case Transformation::Reverse: return "reverse";
    case Transformation::Forward: return "forward";
    }
    return "?";
}

PhaseDiagram::PhaseDiagram(const SmaMaterial& m)
    : m_(m), CM_(m.CM), CA_(m.CA), algorithm_(ZoneAlgorithm::Separated) {
    // The thesis's position-first rule (2.7.1) is only right where the strips are disjoint.
    // Table 3.1's strips intersect above 120 MPa (the lines have different slopes), which
    // its own full cycle reaches (155 MPa), so the overlapped rule is chosen whenever the
    // strips meet anywhere up to 1000 MPa - not only when Ms > As at zero stress.
    if (overlapStressRange(1000.0)) algorithm_ = ZoneAlgorithm::Overlapped;
}

std::optional<std::pair<double, double>> PhaseDiagram::overlapStressRange(double sigmaMax) const {
    // At stress s the forward strip is T in [Mf + s/CM, Ms + s/CM], the reverse strip
    // T in [As + s/CA, Af + s/CA]; they intersect where max(lows) <= min(highs). Both
    // sides are linear in s, so the set of s is an interval: scan finely, then report it.
    std::optional<std::pair<double, double>> r;
    const int n = 4000;
    for (int i = 0; i <= n; ++i) {
        double s = sigmaMax * i / n;
        double lo = std::max(m_.Mf + s / CM_, m_.As + s / CA_);
        double hi = std::min(m_.Ms + s / CM_, m_.Af + s / CA_);
        if (lo <= hi) {
            if (!r) r = std::pair{s, s};
            else r->second = s;
        }
    }
    return r;
}

} // namespace sma
