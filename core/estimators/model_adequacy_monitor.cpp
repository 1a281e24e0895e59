#include "estimators/model_adequacy_monitor.h"
#include "estimators/selfsense_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sma::est {

namespace {
std::string format(const char* f, double a, double b, double c) {
    char buf[200];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return buf;
}
} // namespace

ModelAdequacyMonitor::ModelAdequacyMonitor(const MaterialParams& set, const std::vector<std::string>& names)
    : Af_C_(set.material.Af), Mf_C_(set.material.Mf) {
    const ParameterUncertainty& u = set.uncertainty;
    for (std::size_t i = 0; i < names.size() && i < std::size_t(kMaxParams); ++i) {
        const std::string& n = names[i];
        if (n == "h_scale") watched_.push_back({int(i), n, true, u.h_rel_sd});
        else if (n == "cv_scale") watched_.push_back({int(i), n, true, u.Cv_rel_sd});
        else if (n == "dTtr_C") watched_.push_back({int(i), n, false, u.transformation_T_sd_C});
        else if (n == "Rs_ohm") watched_.push_back({int(i), n, false, u.R_series_sd_ohm});
        // selfsense's stiffness hypotheses sit at ±stiffSplit (3 %) by design, so its learned
        // stiffness moves that far on a matched wire: the rule starts beyond three of those.
        else if (n == "Ks_scale")
            watched_.push_back({int(i), n, true, std::max(u.stiffness_rel_sd, SelfsenseOptions(u).stiffSplit)});
    }
    watched_.erase(std::remove_if(watched_.begin(), watched_.end(), [](const Watched& w) { return !(w.sd > 0); }),
                   watched_.end());
    reset();
}


void ModelAdequacyMonitor::reset() {
    nis_.reset(kNisWindow);
    levelNis_.reset(kLevelWindow);
    warnings_.clear();
}

ModelAdequacyMonitor::Where ModelAdequacyMonitor::where(const Estimate& e) const {
    if (e.zone != 0) return Where::Transforming;
    return e.T_C > 0.5 * (Af_C_ + Mf_C_) ? Where::Hot : Where::Cold;
}

std::optional<AdequacyWarning> ModelAdequacyMonitor::fire(double t, const std::string& cause, const std::string& text) {
    for (const auto& w : warnings_)
        if (w.cause == cause) return std::nullopt;
    warnings_.push_back({t, cause, text});
    return warnings_.back();
}

double ModelAdequacyMonitor::deviation(const Watched& w, const Estimate& e) const {
    const double v = e.params[std::size_t(w.index)];
    if (!std::isfinite(v) || (w.logScale && !(v > 0))) return 0.0;
    return (w.logScale ? std::log(v) : v) / w.sd;
}

ModelAdequacyMonitor::Statistics ModelAdequacyMonitor::observe(const Estimate& e, bool measured) {
    Statistics st;
    if (e.diverged) return st;
    for (const Watched& w : watched_) st.worstDrift = std::max(st.worstDrift, std::abs(deviation(w, e)));
    if (measured && std::isfinite(e.nis)) {
        st.nisMean = nis_.push(e.nis);
        st.levelMean = where(e) == Where::Transforming ? 0.0 : levelNis_.push(e.nis);
    }
    return st;
}

std::optional<AdequacyWarning> ModelAdequacyMonitor::update(double t, const Estimate& e, bool measured) {
    if (e.diverged) return std::nullopt;
    const Statistics st = observe(e, measured);
    if (!st.any()) return std::nullopt;
    const Where at = where(e);
    const char* likely = at == Where::Hot ? "at the hot (austenite) level: the austenite resistivity rhoA or the "
                                            "series resistance is likely off"
                         : at == Where::Cold ? "at rest (martensite): the martensite resistivity rhoM or the "
                                               "pre-stress sigma0 is likely off"
                                             : "during a transformation: the resistance model (mixture 3.43 vs "
                                               "modified 6.35) or the transformation temperatures are likely off";
    std::optional<AdequacyWarning> out;
    for (const Watched& w : watched_) {
        const double dev = deviation(w, e);
        if (std::abs(dev) <= kPriorSds) continue;
        const double v = e.params[std::size_t(w.index)];
        // The stiffness is nearly invisible in R: a learned stiffness far off its calibration points
        // at the bias itself first.
        const char* cause = w.name == "Ks_scale" ? "the bias stiffness (Ks or EI) is likely off its calibration "
                                                   "(calibrate stiffness / beam-modulus), or the resistivities are"
                                                 : likely;
        const std::string text =
            "the model does not fit this wire (t = " + format("%.1f s", t, 0, 0) + "): the learned " + w.name + " is " +
            format("%.4g, %.1f times the set's stated spread (", v, std::abs(dev), 0) +
            (w.logScale ? format("%.3g %%)", 100.0 * w.sd, 0, 0) : format("%.3g)", w.sd, 0, 0)) + " away from the set; " +
            cause + "; run `calibrate wire` with the laser";
        if (auto f = fire(t, "drift:" + w.name, text); f && !out) out = f;
    }
    {
        const double mean = st.nisMean;
        if (mean > kNisLimit) {
            const std::string text = "the model does not fit this wire (t = " + format("%.1f s", t, 0, 0) +
                                     "): the resistance has run outside the filter's predicted spread " +
                                     format("(mean NIS %.2g over the last %.0f samples, against 1) ", mean, double(kNisWindow), 0) +
                                     likely + "; run `calibrate wire` with the laser";
            if (auto f = fire(t, "nis", text); f && !out) out = f;
        }
        const double level = st.levelMean;
        if (level > kLevelLimit) {
            const std::string text =
                "the model does not fit this wire (t = " + format("%.1f s", t, 0, 0) +
                "): at the resistance levels (rest, hot hold) the resistance stays off the prediction " +
                format("(mean NIS %.3g over the last %.0f samples there, against 1): one series resistance cannot "
                       "match both levels, so the resistivities rhoA and rhoM (or the resistance model) are likely "
                       "off",
                       level, double(kLevelWindow), 0) +
                "; run `calibrate wire` with the laser";
            if (auto f = fire(t, "nis:levels", text); f && !out) out = f;
        }
    }
    return out;
}

} // namespace sma::est
