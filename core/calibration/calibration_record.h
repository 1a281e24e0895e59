#pragma once
// How a calibration becomes part of a parameter set: the new values go into a NEW file that
// records the fit under "calibration", a list of
//   {"what": "heat", "when": "2024-05-01T12:00:00.000Z", "from": "rec.csv", "result": {...}}
// (MaterialParams keeps "calibration" verbatim, so the history survives later edits). The old
// file is never overwritten: a lab must be able to go back to the set it trusted before.
#include <chrono>
#include <string>

#include "json/json_value.h"
#include "model/material_params.h"

namespace sma::cal {

// Appends one entry to p.extra["calibration"] (creating the list; a non-list value found there is
// kept as the first entry). when is written as UTC ISO 8601 with milliseconds.
void appendCalibrationRecord(MaterialParams& p, const std::string& what, const std::string& from,
                             const json::Value& result,
                             std::chrono::system_clock::time_point when = std::chrono::system_clock::now());

// The "name" a written set gets: the file name without folder and extension ("fitted.json" -> "fitted").
std::string paramsNameForFile(const std::string& outPath);

// Throws std::invalid_argument when outPath is the input parameter file (inputSpec, a file path
// or a builtin name) or, unless overwrite, when outPath already exists. Cheap: call it before a
// long fit so a bad file name fails at once.
void checkCalibratedOutput(const std::string& outPath, const std::string& inputSpec, bool overwrite = false);

// checkCalibratedOutput, then validates p and writes it to outPath (atomically). Throws
// std::invalid_argument listing violations for an invalid set;
// std::runtime_error naming the path when it cannot be written.
void writeCalibratedParams(const MaterialParams& p, const std::string& outPath, const std::string& inputSpec,
                           bool overwrite = false);

} // namespace sma::cal
