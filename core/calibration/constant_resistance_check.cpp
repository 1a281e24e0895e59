#include "calibration/constant_resistance_check.h"

#include <algorithm>
#include <cmath>

#include "io/number_format.h"

namespace sma::cal {
namespace {

const char* kWhatToRecord =
    ": record a known resistor in place of the wire, at one constant voltage and room temperature (thesis "
    "4.3.3a, docs/calibration.md), not a heated wire";

// "V_cmd_V changes (0 .. 6.2 V)" when the record's voltage is not constant; empty otherwise.
std::string voltageChange(const Recording& rec) {
    auto range = [](const std::vector<double>& v) {
        double lo = INFINITY, hi = -INFINITY;
        for (double x : v)
            if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
        return std::pair{lo, hi};
    };
    auto text = [](const char* col, std::pair<double, double> r) {
        return std::string("the voltage changes (") + col + " " + formatBrief(r.first) + " .. " + formatBrief(r.second) +
               " V)";
    };
    if (const auto* cmd = rec.column("V_cmd_V")) {
        const auto r = range(*cmd);
        return r.first < r.second ? text("V_cmd_V", r) : std::string();
    }
    for (const char* col : {"V_T_V", "V_sma_V"}) {
        const auto* v = rec.column(col);
        if (!v) continue;
        std::vector<double> finite;
        for (double x : *v)
            if (std::isfinite(x)) finite.push_back(x);
        if (finite.empty()) return {};
        std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
        const double median = std::abs(finite[finite.size() / 2]);
        const auto r = range(*v);
        return r.second - r.first > 0.1 * median ? text(col, r) : std::string();
    }
    return {};
}

// The drift of the least-squares line over the record (x = 0 .. 1), its standard error and the
// residual sd; and the von Neumann ratio.
struct Trend {
    double drift = 0, driftSe = 0, residualSd = 0, vonNeumann = 2;
};
Trend trendOf(const std::vector<double>& R) {
    Trend t;
    const std::size_t n = R.size();
    double mx = 0.5, my = 0, sxx = 0, sxy = 0;
    for (double r : R) my += r;
    my /= n;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = n > 1 ? double(i) / double(n - 1) : 0.0;
        sxx += (x - mx) * (x - mx);
        sxy += (x - mx) * (R[i] - my);
    }
    t.drift = sxx > 0 ? sxy / sxx : 0;
    double ssr = 0, var = 0, dd = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = n > 1 ? double(i) / double(n - 1) : 0.0;
        const double e = R[i] - (my + t.drift * (x - mx));
        ssr += e * e;
        var += (R[i] - my) * (R[i] - my);
        if (i > 0) dd += (R[i] - R[i - 1]) * (R[i] - R[i - 1]);
    }
    t.residualSd = std::sqrt(ssr / double(n - 2));
    t.driftSe = sxx > 0 ? t.residualSd / std::sqrt(sxx) : 0;
    if (var > 0) t.vonNeumann = (dd / double(n - 1)) / (var / double(n - 1));
    return t;
}

} // namespace

std::vector<std::string> constantResistanceWarnings(const Recording& rec, const std::vector<double>& R) {
    std::vector<std::string> w;
    const std::string file = rec.source.empty() ? std::string("<recording>") : rec.source;
    if (const std::string v = voltageChange(rec); !v.empty())
        w.push_back(file + ": not a constant-resistance recording: " + v + kWhatToRecord);
    if (R.size() < 50) return w;  // the ratio test needs some samples (its sd is about 2 / sqrt(n))
    const Trend t = trendOf(R);
    if (std::abs(t.drift) > 4 * t.driftSe && std::abs(t.drift) > 0.5 * t.residualSd)
        w.push_back(file + ": not a constant-resistance recording: R drifts by " + formatBrief(t.drift) +
                    " ohm over the record (+- " + formatBrief(t.driftSe) + ", noise sd " + formatBrief(t.residualSd) +
                    " ohm), which the variance would count as noise" + kWhatToRecord);
    else if (t.vonNeumann < 1)
        w.push_back(file + ": not a constant-resistance recording: R wanders (von Neumann ratio " +
                    formatBrief(t.vonNeumann) + ", white noise gives 2), which the variance would count as noise" +
                    kWhatToRecord);
    return w;
}

} // namespace sma::cal
