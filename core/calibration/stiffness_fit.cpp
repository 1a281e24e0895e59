#include "calibration/stiffness_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "calibration/calibration_input.h"
#include "calibration/calibration_record.h"
#include "calibration/linear_fit.h"

namespace sma::cal {

StiffnessData stiffnessDataFromRecording(const Recording& rec) {
    StiffnessData d;
    d.source = rec.source;
    d.forceColumn = std::string(firstPresentColumn(rec, {"mass_g", "force_N"}, "the load of each pair"));
    const auto& delta = requireColumn(rec, "delta_mm");
    const auto& load = *rec.column(d.forceColumn);
    requireFinite(load, d.forceColumn, rec.source);
    requireFinite(delta, "delta_mm", rec.source);
    requireNotConstant(load, d.forceColumn, rec.source);  // before the unit conversion: name what the file has
    d.delta_mm = delta;
    d.force_N = load;
    if (d.forceColumn == "mass_g")
        for (double& f : d.force_N) f *= 1e-3 * kStandardGravity_m_per_s2;
    return d;
}

StiffnessFit fitStiffness(const StiffnessData& data) {
    const std::string& src = data.source;
    const std::string fName = data.forceColumn.empty() ? "force_N" : data.forceColumn;
    requireFinite(data.force_N, fName, src);
    requireFinite(data.delta_mm, "delta_mm", src);
    const LinearFit line = fitLine(data.force_N, data.delta_mm, src, fName, "delta_mm");
    if (!(line.slope > 0))
        throw std::invalid_argument((src.empty() ? "<data>" : src) +
                                    ": the displacement falls as the load grows (slope " + std::to_string(line.slope) +
                                    " mm/N); force and displacement must have the same sign convention");
    StiffnessFit f;
    f.n = line.n;
    f.compliance_mm_per_N = line.slope;
    f.compliance_se = line.slopeSe;
    f.Ks_N_per_mm = 1.0 / line.slope;
    const auto [cLo, cHi] = line.slopeInterval(0.95);
    f.Ks_ci95_low = 1.0 / cHi;
    f.Ks_ci95_high = cLo > 0 ? 1.0 / cLo : std::numeric_limits<double>::infinity();
    f.delta0_mm = line.intercept;
    f.intercept_N = -f.Ks_N_per_mm * line.intercept;
    f.r2 = line.r2;
    f.residualSd_mm = line.residualSd;
    f.force_N = data.force_N;
    f.residuals_mm = line.residuals;
    return f;
}

json::Value toJson(const StiffnessFit& f) {
    json::Value j;
    j.set("Ks_N_per_mm", f.Ks_N_per_mm);
    json::Array ci{json::Value(f.Ks_ci95_low), std::isfinite(f.Ks_ci95_high) ? json::Value(f.Ks_ci95_high)
                                                                               : json::Value(nullptr)};
    j.set("Ks_ci95_N_per_mm", ci);
    j.set("r2", f.r2);
    j.set("intercept_N", f.intercept_N);
    j.set("delta0_mm", f.delta0_mm);
    j.set("residual_sd_mm", f.residualSd_mm);
    j.set("n", static_cast<double>(f.n));
    json::Array res;
    for (double r : f.residuals_mm) res.emplace_back(r);
    j.set("residuals_mm", res);
    return j;
}

MaterialParams applyStiffness(const MaterialParams& p, const StiffnessFit& f, const std::string& from) {
    MaterialParams out = p;
    out.spring.Ks_N_per_mm = f.Ks_N_per_mm;
    json::Value r = toJson(f);
    r.set("previous_Ks_N_per_mm", p.spring.Ks_N_per_mm);
    // The selfsense estimator's stiffness prior follows the fit's interval (0.2 % at least).
    const double sd = relativeSdOfInterval95(f.Ks_N_per_mm, f.Ks_ci95_low, f.Ks_ci95_high, 0.002);
    if (std::isfinite(sd)) {
        r.set("previous_stiffness_rel_sd", p.uncertainty.stiffness_rel_sd);
        out.uncertainty.stiffness_rel_sd = std::min(sd, 0.3);
    }
    appendCalibrationRecord(out, "stiffness", from, r);
    return out;
}

} // namespace sma::cal
