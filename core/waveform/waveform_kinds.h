#pragma once
// The table of waveform types and their numeric fields. One table drives the
// JSON reader, the writer, the validation messages and parameters(), so a field
// name can never differ between them. The index of a field here is its index in
// Waveform::p_ (see Waveform::unclamped for what each one means).
#include "waveform/waveform.h"

#include "io/number_format.h"

#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

namespace sma::waveform_detail {

// Physical ranges (docs/waveforms.md): volts within ±100 V (the output is clamped to [0, Vmax_V]
// <= 20 V anyway; beyond that a value is a typo), periods and decays in (0, 86400] s, times in
// [0, 86400] s, frequencies in (0, 1000] Hz (a rig samples at <= 500 Hz).
enum class Check { Finite, Positive, NonNegative, Unit, Volts, Period, Seconds, Frequency };

struct FieldSpec {
    const char* name;
    bool required;
    double defaultValue;
    Check check;
};

struct KindSpec {
    Waveform::Kind kind;
    const char* name;
    int fieldCount;
    std::array<FieldSpec, 5> fields;
};

// clang-format off
inline constexpr std::array<KindSpec, 8> kKinds{{
    {Waveform::Kind::Constant, "constant", 1, {{{"level_V", true, 0.0, Check::Volts}}}},
    {Waveform::Kind::Square, "square", 5, {{{"low_V", false, 0.0, Check::Volts},
                                            {"high_V", true, 0.0, Check::Volts},
                                            {"period_s", true, 0.0, Check::Period},
                                            {"duty", false, 0.5, Check::Unit},
                                            {"delay_s", false, 0.0, Check::Seconds}}}},
    {Waveform::Kind::Sine, "sine", 4, {{{"offset_V", false, 0.0, Check::Volts},
                                        {"amplitude_V", true, 0.0, Check::Volts},
                                        {"frequency_Hz", true, 0.0, Check::Frequency},
                                        {"phase_deg", false, 0.0, Check::Finite}}}},
    {Waveform::Kind::DecayingSine, "decaying-sine", 5, {{{"offset_V", false, 0.0, Check::Volts},
                                                         {"amplitude_V", true, 0.0, Check::Volts},
                                                         {"decay_s", true, 0.0, Check::Period},
                                                         {"frequency_Hz", true, 0.0, Check::Frequency},
                                                         {"phase_deg", false, 0.0, Check::Finite}}}},
    {Waveform::Kind::Triangle, "triangle", 3, {{{"low_V", false, 0.0, Check::Volts},
                                                {"high_V", true, 0.0, Check::Volts},
                                                {"period_s", true, 0.0, Check::Period}}}},
    {Waveform::Kind::Ramp, "ramp", 3, {{{"from_V", false, 0.0, Check::Volts},
                                        {"to_V", true, 0.0, Check::Volts},
                                        {"ramp_s", true, 0.0, Check::Seconds}}}},
    {Waveform::Kind::Pwl, "pwl", 0, {}},
    {Waveform::Kind::Csv, "csv", 0, {}},
}};
// clang-format on

inline const KindSpec& spec(Waveform::Kind k) {
    for (const auto& s : kKinds)
        if (s.kind == k) return s;
    return kKinds[0];
}

inline const KindSpec* findSpec(std::string_view name) {
    for (const auto& s : kKinds)
        if (name == s.name) return &s;
    return nullptr;
}

inline std::string kindNames() {
    std::string out;
    for (const auto& s : kKinds) out += (out.empty() ? "" : ", ") + std::string(s.name);
    return out;
}

// Shortest round-trip form, with ".0" on integral values so messages read as
// numbers ("got 3.0"), never locale-dependent.
inline std::string formatNumber(double d) {
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    std::string s = formatShortest(d);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

inline constexpr double kMaxWaveformVolts = 100.0;

// "" when value satisfies check, else the requirement ("must be > 0").
inline const char* violation(Check c, double v) {
    if (!std::isfinite(v)) return "must be a finite number";
    switch (c) {
    case Check::Finite: return "";
    case Check::Positive: return v > 0 ? "" : "must be > 0";
    case Check::NonNegative: return v >= 0 ? "" : "must be >= 0";
    case Check::Unit: return v >= 0 && v <= 1 ? "" : "must be in [0, 1]";
    case Check::Volts: return std::abs(v) <= kMaxWaveformVolts ? "" : "must be within ±100 V";
    case Check::Period: return !(v > 0) ? "must be > 0" : v <= kMaxWaveformDuration_s ? "" : "must be at most 86400 s";
    case Check::Seconds: return !(v >= 0) ? "must be >= 0" : v <= kMaxWaveformDuration_s ? "" : "must be at most 86400 s";
    case Check::Frequency: return !(v > 0) ? "must be > 0" : v <= 1000 ? "" : "must be at most 1000 Hz";
    }
    return "";
}

} // namespace sma::waveform_detail
