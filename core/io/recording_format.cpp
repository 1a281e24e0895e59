#include "io/recording_format.h"

#include "io/number_format.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>

namespace sma {

std::string formatUtcTimestamp(std::chrono::system_clock::time_point t) {
    using namespace std::chrono;
    const auto ms = time_point_cast<milliseconds>(t);
    long long msCount = ms.time_since_epoch().count();
    long long secs = msCount / 1000, frac = msCount % 1000;
    if (frac < 0) { // before 1970: floor, so the fraction stays in [0, 1000)
        frac += 1000;
        --secs;
    }
    const std::time_t tt = static_cast<std::time_t>(secs);
    std::tm tm{};
    gmtime_r(&tt, &tm);
    char buf[80]; // 25 characters for any year 0-9999; room for the compiler's worst case
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                  tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(frac));
    return buf;
}

RecordingMetadata makeRecordingMetadata(const RecordingInfo& info) {
    RecordingMetadata m;
    m.emplace_back(recording_keys::formatVersion, std::to_string(kRecordingFormatVersion));
    if (!info.appVersion.empty()) m.emplace_back(recording_keys::appVersion, info.appVersion);
    m.emplace_back(recording_keys::startTimeUtc, formatUtcTimestamp(info.start));
    const std::pair<std::string_view, const std::string*> rest[] = {{recording_keys::params, &info.params},
                                                                     {recording_keys::system, &info.system},
                                                                     {recording_keys::waveform, &info.waveform},
                                                                     {recording_keys::filter, &info.filter},
                                                                     {recording_keys::device, &info.device}};
    for (const auto& [key, value] : rest)
        if (!value->empty()) m.emplace_back(key, *value);
    return m;
}

std::string formatMetadataNumber(double v) {
    char buf[kMaxRecordingNumberChars + 1];
    return std::string(buf, formatRecordingNumber(buf, buf + sizeof buf, v));
}

std::string filterDescription(const std::string& name, double q, double r) {
    return name + " (q " + formatMetadataNumber(q) + ", r " + formatMetadataNumber(r) + ")";
}

std::string_view currentColumnName(std::string_view name) {
    for (const auto& r : recording_columns::kRenamed)
        if (r.before == name) return r.now;
    return name;
}

std::string parameterColumn(std::string_view parameter, std::string_view role) {
    // The learned parameters whose unit is part of their name, and alpha1's 1/°C (6.33).
    static constexpr std::pair<std::string_view, std::string_view> units[] = {{"_C", "C"}, {"_ohm", "ohm"}, {"_MPa", "MPa"}};
    const std::string p(parameter), r(role);
    if (parameter == "alpha1") return p + "_" + r + "_per_C";
    for (const auto& [suffix, unit] : units)
        if (parameter.size() > suffix.size() && parameter.substr(parameter.size() - suffix.size()) == suffix)
            return p.substr(0, p.size() - suffix.size()) + "_" + r + "_" + std::string(unit);
    return p + "_" + r;
}

char* formatRecordingNumber(char* first, char* last, double v) {
    if (std::isnan(v)) { // one spelling, whatever the sign bit or payload
        static constexpr char nan[] = "nan";
        for (int i = 0; i < 3; ++i) first[i] = nan[i];
        return first + 3;
    }
    return formatShortest(first, last, v);
}

NumberParse parseRecordingNumber(std::string_view cell, double& out) {
    auto trim = [](std::string_view s) {
        while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
        while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
        return s;
    };
    cell = trim(cell);
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') cell = trim(cell.substr(1, cell.size() - 2));
    if (cell.empty()) {
        out = std::numeric_limits<double>::quiet_NaN();
        return NumberParse::Ok;
    }
    if (cell.front() == '+') {
        cell.remove_prefix(1);
        if (cell.empty() || cell.front() == '-' || cell.front() == '+') return NumberParse::NotANumber;
    }
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v, std::chars_format::general);
    if (ec == std::errc::result_out_of_range) return NumberParse::OutOfRange;
    if (ec != std::errc() || ptr != cell.data() + cell.size()) return NumberParse::NotANumber;
    out = std::isnan(v) ? std::numeric_limits<double>::quiet_NaN() : v;
    return NumberParse::Ok;
}

} // namespace sma
