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

double measurementVarianceOfRecording(const Recording& rec, double fallback) {
    if (auto n = rec.meta("noise_R_ohm")) {
        const double sd = std::strtod(n->c_str(), nullptr);
        if (sd > 0) return sd * sd;
    }
    return fallback;
}

} // namespace sma
