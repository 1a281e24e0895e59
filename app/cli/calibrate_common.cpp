#include "cli/calibrate_common.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "calibration/calibration_record.h"
#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "io/recording_params.h"

namespace sma::cli {

std::string num(double v, int decimals) { return std::isfinite(v) ? fixed(v, decimals) : std::string("-"); }

std::string sci(double v) {
    if (!std::isfinite(v)) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

std::string pad(std::string s, std::size_t n) {
    if (s.size() < n) s.insert(0, n - s.size(), ' ');
    return s;
}

MaterialParams validated(MaterialParams p) {
    p.validateOrThrow();
    return p;
}

MaterialParams loadSet(const std::string& spec) { return validated(loadParams(spec)); }

SystemKind systemOf(const ArgParser& ap, const Recording* rec, const std::string& cmd) {
    try {
        if (auto s = ap.maybe("system")) return parseSystemKind(*s);
    } catch (const std::invalid_argument& e) {
        throw UsageError(cmd + ": --system: " + e.what());
    }
    return rec ? systemOfRecording(*rec) : SystemKind::Spring;
}

void addOutOptions(ArgParser& ap, bool outRequired) {
    const char* help = "write the calibrated parameter set to this NEW file (never the input)";
    if (outRequired) ap.required("out", "new.json", help);
    else ap.option("out", "new.json", help);
    ap.option("name", "NAME", "name of the written set (default: the file name without extension)");
    ap.flag("force", "allow --out to replace an existing file (never the input set)");
}

void checkOut(const std::string& out, const std::string& inputSpec, bool force) {
    cal::checkCalibratedOutput(out, inputSpec, true);  // never the input set (core's message)
    std::error_code ec;
    if (!force && std::filesystem::exists(out, ec))
        throw std::invalid_argument(out + ": exists already; choose a new file name, or give --force to replace it");
}

void writeOut(const ArgParser& ap, MaterialParams p, const std::string& inputSpec) {
    const std::string out = ap.get("out");
    checkOut(out, inputSpec, ap.isSet("force"));
    p.name = ap.has("name") ? ap.get("name") : cal::paramsNameForFile(out);
    cal::writeCalibratedParams(p, out, inputSpec, ap.isSet("force"));
}

} // namespace sma::cli
