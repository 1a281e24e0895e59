#pragma once
// Reads a voltage table exported from a spreadsheet or recorded on the rig:
//
//   t_s,V
//   0,0
//   8,7
//
// Times (s) strictly ascending from >= 0, voltages (V); blank lines are ignored,
// CRLF line ends and a UTF-8 byte order mark are accepted. Errors name the file
// and the 1-based line: "wave.csv:7: time 2.5 is not after previous time 3.0".
#include "waveform/waveform.h"

#include <string>
#include <string_view>
#include <vector>

namespace sma {

// sourceName is what the messages call the text (usually its path).
std::vector<Waveform::Point> parseWaveformCsv(std::string_view text, const std::string& sourceName);
// Throws WaveformError if the file cannot be read or is malformed.
std::vector<Waveform::Point> readWaveformCsv(const std::string& path);

} // namespace sma
