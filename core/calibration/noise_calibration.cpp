#include "calibration/noise_calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "calibration/calibration_input.h"
#include "calibration/constant_resistance_check.h"
#include "io/number_format.h"

namespace sma::cal {
namespace {
std::string label(const std::string& s) { return s.empty() ? std::string("<data>") : s; }
std::string num(double v) { return formatBrief(v); }
} // namespace

NoiseData noiseDataFromRecording(const Recording& rec, NoiseChannel channel, double R0_ohm) {
    NoiseData d;
    d.source = rec.source;
    if (channel == NoiseChannel::Auto)
        channel = rec.column("R_meas_ohm") ? NoiseChannel::ResistanceColumn : NoiseChannel::Voltages;
    if (channel == NoiseChannel::ResistanceColumn) {
        const auto& R = requireColumn(rec, "R_meas_ohm");
        d.channel = "R_meas_ohm";
        d.R_ohm.reserve(R.size());
        for (double r : R) {
            if (std::isfinite(r)) d.R_ohm.push_back(r);
            else ++d.skipped;
        }
        d.warnings = constantResistanceWarnings(rec, d.R_ohm);
        return d;
    }
    if (!(R0_ohm > 0)) throw std::invalid_argument("the divider's reference resistor R0 must be > 0 ohm");
    requireColumns(rec, {"V_T_V", "V_sma_V"}, rec.source);
    const auto& VT = *rec.column("V_T_V");
    const auto& Vs = *rec.column("V_sma_V");
    d.channel = "V_T_V/V_sma_V (Eq. 4.2, R0 = " + num(R0_ohm) + " ohm)";
    d.R_ohm.reserve(VT.size());
    for (std::size_t i = 0; i < VT.size(); ++i) {
        if (!std::isfinite(VT[i]) || !std::isfinite(Vs[i])) {
            ++d.skipped;
            continue;
        }
        const double drop = VT[i] - Vs[i];
        if (!(drop > 0))
            throw std::invalid_argument(label(rec.source) + ": data row " + std::to_string(i + 1) + ": V_T_V (" +
                                        num(VT[i]) + ") must exceed V_sma_V (" + num(Vs[i]) +
                                        "); the divider gives R = V_sma / (V_T - V_sma) R0 (4.2)");
        d.R_ohm.push_back(Vs[i] / drop * R0_ohm);  // 4.2
    }
    d.warnings = constantResistanceWarnings(rec, d.R_ohm);
    return d;
}

NoiseCalibration calibrateNoise(const NoiseData& data, double nominal_ohm, int bins) {
    const std::string& src = data.source;
    if (!(nominal_ohm > 0) || !std::isfinite(nominal_ohm))
        throw std::invalid_argument("the nominal resistance must be > 0 ohm, got " + num(nominal_ohm));
    requireFinite(data.R_ohm, "resistance", src);
    requireAtLeast(data.R_ohm.size(), 10, "a noise estimate", src);
    const auto [lo, hi] = std::minmax_element(data.R_ohm.begin(), data.R_ohm.end());
    if (*lo == *hi)
        throw std::invalid_argument(label(src) + ": the resistance (" + data.channel + ") is constant at " +
                                    num(*lo) + " ohm: no noise to measure (the ADC step is coarser than the noise?)");
    NoiseCalibration c;
    c.n = data.R_ohm.size();
    c.nominal_ohm = nominal_ohm;
    c.channel = data.channel;
    c.skipped = data.skipped;
    c.warnings = data.warnings;
    double mean = 0;
    for (double r : data.R_ohm) mean += r;
    mean /= c.n;
    double ss = 0;
    for (double r : data.R_ohm) ss += (r - mean) * (r - mean);
    c.mean_ohm = mean;
    c.bias_ohm = mean - nominal_ohm;
    c.variance_ohm2 = ss / static_cast<double>(c.n - 1);
    c.sd_ohm = std::sqrt(c.variance_ohm2);
    c.bias_se_ohm = c.sd_ohm / std::sqrt(static_cast<double>(c.n));
    c.variance_rel_se = std::sqrt(2.0 / static_cast<double>(c.n - 1));
    c.min_ohm = *lo;
    c.max_ohm = *hi;
    c.r_ohm2 = c.variance_ohm2;
    const int nb = std::max(1, bins);
    c.histogram.low_ohm = *lo;
    c.histogram.binWidth_ohm = (*hi - *lo) / nb;
    c.histogram.counts.assign(static_cast<std::size_t>(nb), 0);
    for (double r : data.R_ohm) {
        auto b = static_cast<long long>((r - *lo) / c.histogram.binWidth_ohm);
        b = std::clamp<long long>(b, 0, nb - 1);
        ++c.histogram.counts[static_cast<std::size_t>(b)];
    }
    return c;
}

json::Value toJson(const NoiseCalibration& c) {
    json::Value j;
    j.set("bias_ohm", c.bias_ohm);
    j.set("variance_ohm2", c.variance_ohm2);
    j.set("n", static_cast<double>(c.n));
    j.set("nominal_ohm", c.nominal_ohm);
    j.set("mean_ohm", c.mean_ohm);
    j.set("bias_se_ohm", c.bias_se_ohm);
    j.set("sd_ohm", c.sd_ohm);
    j.set("variance_rel_se", c.variance_rel_se);
    j.set("min_ohm", c.min_ohm);
    j.set("max_ohm", c.max_ohm);
    j.set("r_ohm2", c.r_ohm2);
    j.set("channel", c.channel);
    j.set("skipped", static_cast<double>(c.skipped));
    json::Value h;
    h.set("low_ohm", c.histogram.low_ohm);
    h.set("bin_width_ohm", c.histogram.binWidth_ohm);
    json::Array counts;
    for (auto k : c.histogram.counts) counts.emplace_back(static_cast<double>(k));
    h.set("counts", counts);
    j.set("histogram", h);
    json::Array w;
    for (const auto& x : c.warnings) w.emplace_back(x);
    j.set("warnings", w);
    return j;
}

} // namespace sma::cal
