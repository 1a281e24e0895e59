#include "io/recording_params.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "io/input_file.h"
#include "io/number_format.h"
#include <exception>
#include <stdexcept>

namespace sma {

namespace {
std::string formatNumber(double v) { return formatBrief(v); }
} // namespace

MaterialParams paramsOfRecording(const Recording& rec, std::string* label) {
    auto named = [&](const std::string& l) {
        if (label) *label = l;
    };
    if (auto name = rec.meta("params")) {
        try {
            MaterialParams p = loadParams(*name);
            named(*name);
            return p;
        } catch (const std::exception& e) {
            // "thesis-table-3.1 (edited)" or a file that moved: the embedded copy below says what
            // was used. Without one, falling back to a builtin would run the wrong wire silently.
            if (!rec.meta("params_json"))
                throw std::invalid_argument(rec.source + ": metadata 'params' names a parameter set that cannot be "
                                            "loaded and the recording has no params_json: " + e.what());
        }
    }
    if (auto text = rec.meta("params_json")) {
        named("params_json of " + rec.source);
        try {
            return MaterialParams::fromJson(json::parse(*text));
        } catch (const std::exception& e) {
            throw std::invalid_argument(rec.source + ": metadata 'params_json': " + e.what());
        }
    }
    named("thesis-table-3.1");
    return loadParams("thesis-table-3.1");
}

SystemKind systemOfRecording(const Recording& rec) {
    if (auto s = rec.meta("system")) {
        try {
            return parseSystemKind(*s);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(rec.source + ": metadata 'system': " + e.what());
        }
    }
    return SystemKind::Spring;
}

double metadataNumber(const Recording& rec, const std::string& key, double lo, double hi) {
    const auto text = rec.meta(key);
    if (!text) return std::numeric_limits<double>::quiet_NaN();
    double v = 0;
    // The recording's own number rule: '.' decimal, the whole value ("1,5" is not 1).
    if (parseRecordingNumber(*text, v) != NumberParse::Ok || !std::isfinite(v) || text->empty())
        throw std::invalid_argument(rec.source + ": metadata '" + key + "': " + quoteExcerpt(*text) +
                                    " is not a number ('.' as the decimal point)");
    if (!(v >= lo && v <= hi))
        throw std::invalid_argument(rec.source + ": metadata '" + key + "': " + quoteExcerpt(*text) + " is outside [" +
                                    formatNumber(lo) + ", " + formatNumber(hi) + "]");
    return v;
}

double measurementVarianceOfRecording(const Recording& rec, double fallback) {
    // A resistance noise sd: above 0, and far below the wire's few ohms.
    const double sd = metadataNumber(rec, "noise_R_ohm", 1e-9, 100.0);
    return std::isfinite(sd) ? sd * sd : fallback;
}

} // namespace sma
