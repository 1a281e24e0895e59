// Evaluation, sampling and validation of a Waveform (the JSON side is in
// waveform_json.cpp).
#include "waveform/waveform.h"

#include "waveform/waveform_kinds.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sma {

using namespace waveform_detail;

namespace {

// Linear interpolation in a table with strictly ascending times; holds the first
// value before the first point and the last value after the last one.
double interpolate(const std::vector<Waveform::Point>& pts, double t) {
    auto it = std::upper_bound(pts.begin(), pts.end(), t,
                               [](double x, const Waveform::Point& p) { return x < p.first; });
    if (it == pts.begin()) return pts.front().second;
    if (it == pts.end()) return pts.back().second;
    const auto& [t1, v1] = *it;
    const auto& [t0, v0] = *(it - 1);
    return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

} // namespace

double Waveform::unclamped(double t) const {
    constexpr double twoPi = 2.0 * std::numbers::pi;
    constexpr double degToRad = std::numbers::pi / 180.0;
    switch (kind_) {
    case Kind::Constant: return p_[0];
    case Kind::Square: {
        // low_V, high_V, period_s, duty, delay_s: low until delay_s, then each
        // period starts high for duty * period_s (thesis 4.3.4 "step inputs").
        const double low = p_[0], high = p_[1], period = p_[2], duty = p_[3], delay = p_[4];
        if (t < delay) return low;
        const double phase = std::fmod(t - delay, period);
        return phase < duty * period ? high : low;
    }
    case Kind::Sine:
        // offset_V, amplitude_V, frequency_Hz, phase_deg (thesis 4.3.3: 3.8 V + 2.7 V sin, 0.1 Hz).
        return p_[0] + p_[1] * std::sin(twoPi * p_[2] * t + p_[3] * degToRad);
    case Kind::DecayingSine:
        // offset_V, amplitude_V, decay_s, frequency_Hz, phase_deg (Fig. 4.12a).
        return p_[0] + p_[1] * std::exp(-t / p_[2]) * std::sin(twoPi * p_[3] * t + p_[4] * degToRad);
    case Kind::Triangle: {
        // low_V, high_V, period_s: rises low -> high in the first half period, falls back in the second.
        const double low = p_[0], high = p_[1], period = p_[2];
        const double x = std::fmod(t, period) / period;
        return x < 0.5 ? low + (high - low) * 2.0 * x : high - (high - low) * (2.0 * x - 1.0);
    }
    case Kind::Ramp: {
        // from_V, to_V, ramp_s: linear from -> to over ramp_s, then holds to_V.
        const double from = p_[0], to = p_[1], ramp = p_[2];
        return t >= ramp ? to : from + (to - from) * t / ramp;
    }
    case Kind::Pwl:
    case Kind::Csv: return table_ && !table_->empty() ? interpolate(*table_, t) : 0.0;
    }
    return 0.0;
}

double Waveform::voltage(double t_s) const {
    if (!(t_s >= 0.0 && t_s <= duration_s_)) return 0.0; // also catches NaN
    const double v = unclamped(t_s);
    if (!(v > 0.0)) return 0.0;
    return v < vmax_V_ ? v : vmax_V_;
}

std::string Waveform::type() const { return spec(kind_).name; }

std::vector<std::pair<std::string, double>> Waveform::parameters() const {
    const KindSpec& s = spec(kind_);
    std::vector<std::pair<std::string, double>> out;
    for (int i = 0; i < s.fieldCount; ++i) out.emplace_back(s.fields[i].name, p_[i]);
    return out;
}

const std::vector<Waveform::Point>& Waveform::points() const {
    static const std::vector<Point> empty;
    return table_ ? *table_ : empty;
}

std::vector<std::pair<double, double>> Waveform::sample(double dt_s) const {
    constexpr double kMaxSamples = 1e7;
    if (!(dt_s > 0.0) || !std::isfinite(dt_s))
        throw WaveformError("sample: dt_s must be > 0, got " + formatNumber(dt_s));
    const double steps = std::floor(duration_s_ / dt_s * (1.0 + 1e-12));
    if (steps + 2 > kMaxSamples)
        throw WaveformError("sample: dt_s " + formatNumber(dt_s) + " gives more than 10 million samples over " +
                            formatNumber(duration_s_) + " s");
    const auto n = static_cast<std::size_t>(steps);
    std::vector<std::pair<double, double>> out;
    out.reserve(n + 2);
    for (std::size_t i = 0; i <= n; ++i) {
        const double t = std::min(static_cast<double>(i) * dt_s, duration_s_); // no accumulated error
        out.emplace_back(t, voltage(t));
    }
    if (out.back().first < duration_s_ - 1e-9 * dt_s) out.emplace_back(duration_s_, voltage(duration_s_));
    return out;
}

void Waveform::validate() const {
    const KindSpec& s = spec(kind_);
    if (!(duration_s_ > 0.0 && duration_s_ <= kMaxWaveformDuration_s))
        throw WaveformError(std::string(s.name) + ".duration_s must be in (0, " +
                            formatNumber(kMaxWaveformDuration_s) + "] s, got " + formatNumber(duration_s_));
    if (!(vmax_V_ > 0.0 && vmax_V_ <= kSupplyMax_V))
        throw WaveformError(std::string(s.name) + ".Vmax_V must be in (0, " + formatNumber(kSupplyMax_V) +
                            "] V (the supply's range), got " + formatNumber(vmax_V_));
    for (int i = 0; i < s.fieldCount; ++i) {
        const char* why = violation(s.fields[i].check, p_[i]);
        if (*why)
            throw WaveformError(std::string(s.name) + "." + s.fields[i].name + " " + why + ", got " +
                                formatNumber(p_[i]));
    }
    if (kind_ == Kind::Pwl || kind_ == Kind::Csv) {
        const std::string field = kind_ == Kind::Pwl ? "pwl.points" : "csv.file";
        if (!table_ || table_->empty()) throw WaveformError(field + " must hold at least one [t_s, V] point");
        for (std::size_t i = 0; i < table_->size(); ++i) {
            const auto [t, v] = (*table_)[i];
            const std::string where = field + "[" + std::to_string(i) + "]";
            if (!std::isfinite(t) || !std::isfinite(v))
                throw WaveformError(where + " must hold finite numbers, got [" + formatNumber(t) + ", " +
                                    formatNumber(v) + "]");
            if (i == 0 && t < 0.0) throw WaveformError(where + ": time " + formatNumber(t) + " is negative");
            if (std::abs(v) > kMaxWaveformVolts)
                throw WaveformError(where + ": voltage " + formatNumber(v) + " must be within ±100 V");
            if (i > 0 && !(t > (*table_)[i - 1].first))
                throw WaveformError(where + ": time " + formatNumber(t) + " is not after previous time " +
                                    formatNumber((*table_)[i - 1].first));
        }
    }
}

Waveform Waveform::constant(double level_V, double duration_s, double vmax_V) {
    Waveform w;
    w.kind_ = Kind::Constant;
    w.name_ = "constant";
    w.p_[0] = level_V;
    w.duration_s_ = duration_s;
    w.vmax_V_ = vmax_V;
    w.validate();
    return w;
}

Waveform Waveform::pwl(std::vector<Point> points, double duration_s, double vmax_V) {
    Waveform w;
    w.kind_ = Kind::Pwl;
    w.name_ = "pwl";
    w.table_ = std::make_shared<const std::vector<Point>>(std::move(points));
    w.duration_s_ = duration_s;
    w.vmax_V_ = vmax_V;
    w.validate();
    return w;
}

} // namespace sma
