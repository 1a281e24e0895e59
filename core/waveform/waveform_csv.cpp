// CSV voltage tables (format in waveform_csv.h).
#include "waveform/waveform_csv.h"

#include "io/input_file.h"
#include "waveform/waveform_kinds.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace sma {

using waveform_detail::formatNumber;

namespace {

constexpr std::size_t kMaxWaveformCsvLine = 1024;

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> splitFields(std::string_view line) {
    std::vector<std::string_view> out;
    for (;;) {
        auto comma = line.find(',');
        out.push_back(trim(line.substr(0, comma)));
        if (comma == std::string_view::npos) return out;
        line.remove_prefix(comma + 1);
    }
}

// from_chars: locale independent, and it must consume the whole field.
bool toNumber(std::string_view s, double& out) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
}

} // namespace

std::vector<Waveform::Point> parseWaveformCsv(std::string_view text, const std::string& src) {
    auto fail = [&](std::size_t line, const std::string& msg) -> WaveformError {
        return WaveformError(src + ":" + std::to_string(line) + ": " + msg);
    };
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    std::vector<Waveform::Point> pts;
    bool headerSeen = false;
    std::size_t lineNo = 0;
    while (!text.empty()) {
        auto nl = text.find('\n');
        std::string_view line = trim(text.substr(0, nl));
        text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
        ++lineNo;
        if (line.empty()) continue;
        // A row is "time,voltage": a longer line is not one (and is not split into 100k fields).
        if (line.size() > kMaxWaveformCsvLine)
            throw fail(lineNo, "line of " + std::to_string(line.size()) + " characters is longer than a 't_s,V' row may be (" +
                                   std::to_string(kMaxWaveformCsvLine) + "): " + quoteExcerpt(line));
        auto fields = splitFields(line);
        if (!headerSeen) {
            if (fields.size() != 2 || fields[0] != "t_s" || fields[1] != "V")
                throw fail(lineNo, "expected the header 't_s,V', got " + quoteExcerpt(line));
            headerSeen = true;
            continue;
        }
        if (fields.size() != 2)
            throw fail(lineNo, "expected 2 columns 'time,voltage', got " + std::to_string(fields.size()));
        double t = 0, v = 0;
        if (!toNumber(fields[0], t))
            throw fail(lineNo, "time " + quoteExcerpt(fields[0]) + " is not a finite number");
        if (!toNumber(fields[1], v))
            throw fail(lineNo, "voltage " + quoteExcerpt(fields[1]) + " is not a finite number");
        if (pts.empty() && t < 0) throw fail(lineNo, "time " + formatNumber(t) + " is negative");
        if (!pts.empty() && !(t > pts.back().first))
            throw fail(lineNo, "time " + formatNumber(t) + " is not after previous time " +
                                   formatNumber(pts.back().first));
        pts.emplace_back(t, v);
    }
    if (!headerSeen) throw WaveformError(src + ": the file is empty (expected the header 't_s,V')");
    if (pts.empty()) throw WaveformError(src + ": no data rows after the header 't_s,V'");
    if (!(pts.back().first > 0))
        throw WaveformError(src + ": the last time must be > 0 s (it is the waveform's duration), got " +
                            formatNumber(pts.back().first));
    if (pts.back().first > kMaxWaveformDuration_s)
        throw WaveformError(src + ": the last time " + formatNumber(pts.back().first) +
                            " s exceeds the longest waveform (" + formatNumber(kMaxWaveformDuration_s) + " s)");
    return pts;
}

std::vector<Waveform::Point> readWaveformCsv(const std::string& path) {
    std::string text;
    try {
        text = readInputFile(path, InputKind::Waveform);
    } catch (const InputFileError& e) {
        throw WaveformError(e.what());
    }
    return parseWaveformCsv(text, path);
}

} // namespace sma
