#pragma once
// Reads a recording (docs/recording-format.md). Lenient where other tools differ, strict where data
// would be wrong:
//  * blank lines are skipped; '#' lines before the header are metadata when they look like
//    `# key: value` (key of letters, digits, '_', '-', '.'), comments otherwise; `# event: ...`
//    lines anywhere are events; other '#' lines after the header are comments;
//  * the header is the first other line; blanks and one pair of quotes around names are dropped;
//    an empty name becomes "column_<n>" (with a warning); a repeated name is an error;
//  * each row must have one cell per column; cells are numbers ('.' decimal, any locale), "nan",
//    "inf", or empty (NaN); t_s, if present, must be a non-decreasing number;
//  * a malformed last line without an end of line (the writer or the machine died mid-line) is
//    dropped with a warning naming it; in a file that has a format_version key (so a RecordingWriter
//    wrote it, which ends every row) an unterminated last line is dropped even if it parses, since
//    its last number may be cut short;
//  * a recording is any size (it is streamed), but a line is at most kMaxRecordingLineBytes (room for
//    a params_json or waveform_json metadata line of a 16 MB document) and the header at most
//    kMaxRecordingColumns columns; both are checked as the text arrives, in linear time, so a
//    device, a file without line breaks or a 100k-column header is refused at once;
//  * the path must name a regular file (io/input_file.h);
//  * everything else malformed throws RecordingError with file, line and column.
// No input makes it crash or throw anything but RecordingError (std::bad_alloc aside).
#include <iosfwd>
#include <string>
#include <string_view>

#include "io/recording_data.h"

namespace sma {

inline constexpr std::size_t kMaxRecordingLineBytes = 32u << 20;
inline constexpr std::size_t kMaxRecordingColumns = 4096;

Recording readRecording(const std::string& path);
Recording readRecording(std::istream& in, const std::string& sourceName);
Recording readRecordingFromString(std::string_view text, const std::string& sourceName = "<string>");

} // namespace sma
