#pragma once
// Voltage profiles of the thesis scenarios, written out here so the physics tests do not
// depend on the waveform module (the builtin waveforms are pinned separately).
#include <algorithm>
#include <utility>
#include <vector>

namespace sma::profiles {

inline double pwl(const std::vector<std::pair<double, double>>& p, double t) {
    if (t <= p.front().first) return p.front().second;
    for (size_t i = 0; i + 1 < p.size(); ++i)
        if (t <= p[i + 1].first) {
            const double a = (t - p[i].first) / (p[i + 1].first - p[i].first);
            return p[i].second + a * (p[i + 1].second - p[i].second);
        }
    return p.back().second;
}

// thesis-full: 0 -> 7 V in 8 s, hold to 11 s, back to 0 V by 19 s (Fig. 3.6a / 3.7a).
inline double thesisFull(double t) { return pwl({{0, 0}, {8, 7}, {11, 7}, {19, 0}, {30, 0}}, t); }
// thesis-partial: 7 V -> 3.9 V -> 7 V -> 0 (Fig. 3.8a).
inline double thesisPartial(double t) {
    return pwl({{0, 0}, {10, 7}, {20, 7}, {25, 3.9}, {40, 3.9}, {45, 7}, {60, 7}, {65, 0}, {80, 0}}, t);
}

} // namespace sma::profiles
