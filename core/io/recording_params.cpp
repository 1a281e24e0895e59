#include "io/recording_params.h"

#include <cstdlib>
#include <exception>
#include <stdexcept>

namespace sma {

MaterialParams paramsOfRecording(const Recording& rec, std::string* label) {
    auto named = [&](const std::string& l) {
        if (label) *label = l;
    };
    if (auto name = rec.meta("params")) {
        try {
            MaterialParams p = loadParams(*name);
            named(*name);
            return p;
        } catch (const std::exception&) {
            // "thesis-table-3.1 (edited)" or a file that moved: the embedded copy below says what was used.
        }
    }
    if (auto text = rec.meta("params_json")) {
        named("params_json of " + rec.source);
        return MaterialParams::fromJson(json::parse(*text));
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

double measurementVarianceOfRecording(const Recording& rec, double fallback) {
    if (auto n = rec.meta("noise_R_ohm")) {
        const double sd = std::strtod(n->c_str(), nullptr);
        if (sd > 0) return sd * sd;
    }
    return fallback;
}

} // namespace sma
