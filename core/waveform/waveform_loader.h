#pragma once
// Finds a waveform by what the operator typed: a builtin name ("thesis-full"),
// a JSON description file, or a CSV table (by the .csv extension).
#include "waveform/waveform.h"

#include <string>
#include <vector>

namespace sma {

// The builtin waveforms (resources/waveforms/*.json, embedded at build time), sorted.
std::vector<std::string> builtinWaveformNames();

// Throws WaveformError listing the builtin names if there is no such builtin.
Waveform builtinWaveform(const std::string& name);

// spec ending in ".csv": a CSV table (waveform_csv.h), named after the file.
// spec ending in ".json", or naming an existing file: a JSON description; csv
// files it refers to are resolved against its folder. Otherwise a builtin name.
// Errors name the file (and line/column or field); an unknown spec lists the builtins.
// Throws WaveformError, or json::ParseError for malformed JSON.
Waveform loadWaveform(const std::string& spec);

} // namespace sma
