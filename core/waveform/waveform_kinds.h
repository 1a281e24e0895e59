#pragma once
// The table of waveform types and their numeric fields. One table drives the
// JSON reader, the writer, the validation messages and parameters(), so a field
// name can never differ between them. The index of a field here is its index in
// Waveform::p_ (see Waveform::unclamped for what each one means).
#include "waveform/waveform.h"

#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

namespace sma::waveform_detail {

enum class Check { Finite, Positive, NonNegative, Unit };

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
    {Waveform::Kind::Constant, "constant", 1, {{{"level_V", true, 0.0, Check::Finite}}}},
    {Waveform::Kind::Square, "square", 5, {{{"low_V", false, 0.0, Check::Finite},
                                            {"high_V", true, 0.0, Check::Finite},
                                            {"period_s", true, 0.0, Check::Positive},
                                            {"duty", false, 0.5, Check::Unit},
                                            {"delay_s", false, 0.0, Check::NonNegative}}}},
    {Waveform::Kind::Sine, "sine", 4, {{{"offset_V", false, 0.0, Check::Finite},
                                        {"amplitude_V", true, 0.0, Check::Finite},
                                        {"frequency_Hz", true, 0.0, Check::Positive},
                                        {"phase_deg", false, 0.0, Check::Finite}}}},
    {Waveform::Kind::DecayingSine, "decaying-sine", 5, {{{"offset_V", false, 0.0, Check::Finite},
                                                         {"amplitude_V", true, 0.0, Check::Finite},
                                                         {"decay_s", true, 0.0, Check::Positive},
                                                         {"frequency_Hz", true, 0.0, Check::Positive},
                                                         {"phase_deg", false, 0.0, Check::Finite}}}},
    {Waveform::Kind::Triangle, "triangle", 3, {{{"low_V", false, 0.0, Check::Finite},
                                                {"high_V", true, 0.0, Check::Finite},
                                                {"period_s", true, 0.0, Check::Positive}}}},
    {Waveform::Kind::Ramp, "ramp", 3, {{{"from_V", false, 0.0, Check::Finite},
                                        {"to_V", true, 0.0, Check::Finite},
                                        {"ramp_s", true, 0.0, Check::NonNegative}}}},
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
    char buf[32];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, d);
    std::string s(buf, ptr);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

// "" when value satisfies check, else the requirement ("must be > 0").
inline const char* violation(Check c, double v) {
    if (!std::isfinite(v)) return "must be a finite number";
    switch (c) {
    case Check::Finite: return "";
    case Check::Positive: return v > 0 ? "" : "must be > 0";
    case Check::NonNegative: return v >= 0 ? "" : "must be >= 0";
    case Check::Unit: return v >= 0 && v <= 1 ? "" : "must be in [0, 1]";
    }
    return "";
}

} // namespace sma::waveform_detail
