#include "calibration/calibration_record.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "io/recording_format.h"

namespace sma::cal {

void appendCalibrationRecord(MaterialParams& p, const std::string& what, const std::string& from,
                             const json::Value& result, std::chrono::system_clock::time_point when) {
    json::Value entry;
    entry.set("what", what);
    entry.set("when", formatUtcTimestamp(when));
    entry.set("from", from);
    entry.set("result", result);
    json::Value list;
    if (const json::Value* old = p.extra.find("calibration")) {
        if (old->isArray()) list = *old;
        else list.push_back(*old);
    }
    list.push_back(entry);
    p.extra.set("calibration", list);
}

std::string paramsNameForFile(const std::string& outPath) {
    const std::string stem = std::filesystem::path(outPath).stem().string();
    return stem.empty() ? std::string("calibrated") : stem;
}

void checkCalibratedOutput(const std::string& outPath, const std::string& inputSpec, bool overwrite) {
    namespace fs = std::filesystem;
    if (outPath.empty()) throw std::invalid_argument("no output file given for the calibrated parameter set");
    std::error_code ec;
    const fs::path out(outPath), in(inputSpec);
    const bool outExists = fs::exists(out, ec);
    if (!inputSpec.empty() && fs::exists(in, ec) && outExists && fs::equivalent(in, out, ec))
        throw std::invalid_argument(outPath + ": is the input parameter file " + inputSpec +
                                    "; a calibration writes a new file and never overwrites the set it started from");
    std::error_code ecIn, ecOut;
    const fs::path inCanonical = fs::weakly_canonical(in, ecIn), outCanonical = fs::weakly_canonical(out, ecOut);
    if (!inputSpec.empty() && !ecIn && !ecOut && inCanonical == outCanonical)
        throw std::invalid_argument(outPath + ": is the input parameter file " + inputSpec +
                                    "; a calibration writes a new file and never overwrites the set it started from");
    if (outExists && !overwrite)
        throw std::invalid_argument(outPath + ": exists already; choose a new file name (or allow overwriting)");
}

void writeCalibratedParams(const MaterialParams& p, const std::string& outPath, const std::string& inputSpec,
                           bool overwrite) {
    checkCalibratedOutput(outPath, inputSpec, overwrite);
    p.validateOrThrow();
    json::writeFile(outPath, p.toJson());
}

} // namespace sma::cal
