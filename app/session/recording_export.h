#pragma once
// Copies the rows of a recording whose time lies in [t0, t1] into a new recording (same
// metadata, columns and the events in the range), for "export visible range" and the
// replay's "export range". Numbers are copied exactly (core's reader and writer round-trip).
#include <string>

#include "io/recording_data.h"

namespace sma::app {

// Returns the number of rows written. Throws RecordingError / std::runtime_error naming the file.
std::size_t exportRecordingRange(const Recording& rec, const std::string& outPath, double t0_s, double t1_s);
std::size_t exportRecordingRange(const std::string& inPath, const std::string& outPath, double t0_s, double t1_s);

} // namespace sma::app
