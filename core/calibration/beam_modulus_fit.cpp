#include "calibration/beam_modulus_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "calibration/calibration_input.h"
#include "calibration/calibration_record.h"
#include "calibration/linear_fit.h"

namespace sma::cal {
namespace {

std::string label(const std::string& s) { return s.empty() ? std::string("<data>") : s; }

// Running sums of a least-squares line over a growing index range. Values are taken relative
// to a reference point so the sums stay well conditioned.
struct LineSums {
    double x0 = 0, y0 = 0;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    void add(double x, double y) {
        x -= x0;
        y -= y0;
        n += 1;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
    }
    void remove(double x, double y) {
        x -= x0;
        y -= y0;
        n -= 1;
        sx -= x;
        sy -= y;
        sxx -= x * x;
        sxy -= x * y;
        syy -= y * y;
    }
    double Sxx() const { return sxx - sx * sx / n; }
    double slope() const { return (sxy - sx * sy / n) / Sxx(); }
    double meanX() const { return x0 + sx / n; }
    double predict(double x) const { return y0 + sy / n + slope() * (x - meanX()); }
};

// Indices [first, last] of the linear range, by the rule in the header.
std::pair<std::size_t, std::size_t> detectLinearRange(const std::vector<double>& x, const std::vector<double>& y,
                                                      const BeamModulusOptions& o, const std::string& src) {
    const std::size_t peak = static_cast<std::size_t>(std::max_element(y.begin(), y.end()) - y.begin());
    const std::size_t m = peak + 1;
    if (m < 5)
        throw std::invalid_argument(label(src) + ": the stress peaks at data row " + std::to_string(peak + 1) +
                                    "; detecting the linear range needs at least 5 points up to the peak (or give "
                                    "the range)");
    const std::size_t w = std::min(m, std::max<std::size_t>(5, m / 10));
    LineSums win;
    win.x0 = x[0];
    win.y0 = y[0];
    for (std::size_t i = 0; i < w; ++i) win.add(x[i], y[i]);
    std::size_t bestStart = 0;
    double bestSlope = win.Sxx() > 0 ? win.slope() : -INFINITY;
    for (std::size_t s = 1; s + w <= m; ++s) {
        win.remove(x[s - 1], y[s - 1]);
        win.add(x[s + w - 1], y[s + w - 1]);
        const double sl = win.Sxx() > 1e-300 ? win.slope() : -INFINITY;
        if (sl > bestSlope) {
            bestSlope = sl;
            bestStart = s;
        }
    }
    if (!(bestSlope > 0))
        throw std::invalid_argument(label(src) + ": the stress does not rise with the strain anywhere before the "
                                    "peak; no linear elastic range found");
    // Noise from the seed window's residuals (exact, not from the running sums).
    std::vector<double> sx(x.begin() + bestStart, x.begin() + bestStart + w);
    std::vector<double> sy(y.begin() + bestStart, y.begin() + bestStart + w);
    const double noise = fitLine(sx, sy, src, "strain", "stress_MPa").residualSd;

    LineSums fit;
    fit.x0 = x[bestStart];
    fit.y0 = y[bestStart];
    for (std::size_t i = bestStart; i < bestStart + w; ++i) fit.add(x[i], y[i]);
    std::size_t a = bestStart, b = bestStart + w - 1;
    auto inBand = [&](std::size_t i) {
        const double pred = fit.predict(x[i]);
        const double dx = x[i] - fit.meanX();
        const double sdPred = noise * std::sqrt(1.0 + 1.0 / fit.n + dx * dx / fit.Sxx());
        return std::abs(y[i] - pred) <= o.noiseSigmas * sdPred + o.relTolerance * std::abs(pred);
    };
    const std::size_t run = static_cast<std::size_t>(std::max(1, o.runLength));
    bool growRight = true, growLeft = true;
    while (growRight || growLeft) {
        if (growRight) {
            growRight = false;
            for (std::size_t k = 1; k <= run && b + k < m; ++k)
                if (inBand(b + k)) {
                    for (std::size_t i = b + 1; i <= b + k; ++i) fit.add(x[i], y[i]);
                    b += k;
                    growRight = true;
                    break;
                }
        }
        if (growLeft) {
            growLeft = false;
            for (std::size_t k = 1; k <= run && k <= a; ++k)
                if (inBand(a - k)) {
                    for (std::size_t i = a - k; i < a; ++i) fit.add(x[i], y[i]);
                    a -= k;
                    growLeft = true;
                    break;
                }
        }
    }
    return {a, b};
}

} // namespace

TensileData tensileDataFromRecording(const Recording& rec) {
    TensileData d;
    d.source = rec.source;
    const std::string_view sc = firstPresentColumn(rec, {"strain", "strain_pct"}, "the strain of the tensile test");
    const auto& stress = requireColumn(rec, "stress_MPa");
    requireFinite(*rec.column(sc), sc, rec.source);
    requireFinite(stress, "stress_MPa", rec.source);
    d.strain = *rec.column(sc);
    d.percentInFile = sc == "strain_pct";
    if (d.percentInFile)
        for (double& e : d.strain) e *= 0.01;
    d.stress_MPa = stress;
    return d;
}

BeamModulusFit fitBeamModulus(const TensileData& data, const BeamGeometry& g, const BeamModulusOptions& o) {
    const std::string& src = data.source;
    const char* strainName = data.percentInFile ? "strain_pct" : "strain";
    if (data.strain.size() != data.stress_MPa.size())
        throw std::invalid_argument(label(src) + ": strain and stress_MPa have different lengths");
    requireFinite(data.strain, strainName, src);
    requireFinite(data.stress_MPa, "stress_MPa", src);
    requireAtLeast(data.strain.size(), 3, "the modulus fit", src);
    requireNotConstant(data.strain, strainName, src);
    requireNotConstant(data.stress_MPa, "stress_MPa", src);
    if (!(g.width_mm > 0) || !(g.thickness_mm > 0))
        throw std::invalid_argument("the parameter set's beam has no width_mm/thickness_mm; EI = E b h^3 / 12 needs both");

    BeamModulusFit f;
    std::vector<double> x, y;
    if (o.strainRange) {
        const auto [lo, hi] = *o.strainRange;
        if (!(lo < hi)) throw std::invalid_argument("strain range: low end must be below the high end");
        bool started = false;
        for (std::size_t i = 0; i < data.strain.size(); ++i)
            if (data.strain[i] >= lo && data.strain[i] <= hi) {
                if (!started) f.first = i;
                started = true;
                f.last = i;
                x.push_back(data.strain[i]);
                y.push_back(data.stress_MPa[i]);
            }
        if (x.size() < 3)
            throw std::invalid_argument(label(src) + ": the strain range [" + std::to_string(lo) + ", " +
                                        std::to_string(hi) + "] holds " + std::to_string(x.size()) +
                                        " points; the fit needs at least 3");
    } else {
        const auto [a, b] = detectLinearRange(data.strain, data.stress_MPa, o, src);
        f.first = a;
        f.last = b;
        f.detected = true;
        x.assign(data.strain.begin() + a, data.strain.begin() + b + 1);
        y.assign(data.stress_MPa.begin() + a, data.stress_MPa.begin() + b + 1);
    }
    const LinearFit line = fitLine(x, y, src, strainName, "stress_MPa");
    if (!(line.slope > 0))
        throw std::invalid_argument(label(src) + ": the fitted modulus is not positive (" +
                                    std::to_string(line.slope) + " MPa)");
    f.E_MPa = line.slope;
    std::tie(f.E_ci95_low, f.E_ci95_high) = line.slopeInterval(0.95);
    f.intercept_MPa = line.intercept;
    f.r2 = line.r2;
    f.residualSd_MPa = line.residualSd;
    f.n = line.n;
    f.strainLow = *std::min_element(x.begin(), x.end());
    f.strainHigh = *std::max_element(x.begin(), x.end());
    f.residuals_MPa = line.residuals;
    f.width_mm = g.width_mm;
    f.thickness_mm = g.thickness_mm;
    f.EI_Nmm2 = f.E_MPa * g.width_mm * g.thickness_mm * g.thickness_mm * g.thickness_mm / 12.0;
    return f;
}

json::Value toJson(const BeamModulusFit& f) {
    json::Value j;
    j.set("E_MPa", f.E_MPa);
    j.set("EI_Nmm2", f.EI_Nmm2);
    j.set("E_ci95_MPa", json::Array{json::Value(f.E_ci95_low), json::Value(f.E_ci95_high)});
    j.set("r2", f.r2);
    j.set("intercept_MPa", f.intercept_MPa);
    j.set("residual_sd_MPa", f.residualSd_MPa);
    j.set("strain_range", json::Array{json::Value(f.strainLow), json::Value(f.strainHigh)});
    j.set("rows", json::Array{json::Value(static_cast<double>(f.first + 1)), json::Value(static_cast<double>(f.last + 1))});
    j.set("n", static_cast<double>(f.n));
    j.set("detected_range", f.detected);
    j.set("width_mm", f.width_mm);
    j.set("thickness_mm", f.thickness_mm);
    return j;
}

MaterialParams applyBeamModulus(const MaterialParams& p, const BeamModulusFit& f, const std::string& from) {
    MaterialParams out = p;
    out.beam.geometry.E_MPa = f.E_MPa;
    out.beam.geometry.EI_Nmm2 = f.EI_Nmm2;
    json::Value r = toJson(f);
    r.set("previous_E_MPa", p.beam.geometry.E_MPa);
    r.set("previous_EI_Nmm2", p.beam.geometry.EI_Nmm2);
    // The bias stiffness prior follows the modulus interval (EI scales with E; 0.2 % at least).
    const double sd = relativeSdOfInterval95(f.E_MPa, f.E_ci95_low, f.E_ci95_high, 0.002);
    if (std::isfinite(sd)) {
        r.set("previous_stiffness_rel_sd", p.uncertainty.stiffness_rel_sd);
        out.uncertainty.stiffness_rel_sd = std::min(sd, 0.3);
    }
    appendCalibrationRecord(out, "beam-modulus", from, r);
    return out;
}

} // namespace sma::cal
