#pragma once
// A recording in memory (see io/recording_format.h and docs/recording-format.md), as the reader
// returns it, and the error type of the reader.
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/recording_format.h"

namespace sma {

// Malformed recording. what() reads like "run.csv:17: column 3 (V_T_V): 'abc' is not a number".
// line is 1-based (0: the file as a whole), column the 1-based cell index (0: none) and
// character the 1-based byte offset of that cell in the line (0: none).
class RecordingError : public std::runtime_error {
public:
    RecordingError(std::string file, std::size_t line, std::size_t column, std::size_t character,
                   const std::string& message);
    const std::string& file() const { return file_; }
    std::size_t line() const { return line_; }
    std::size_t column() const { return column_; }
    std::size_t character() const { return character_; }
    const std::string& message() const { return message_; } // without the "file:line: " prefix

private:
    std::string file_;
    std::size_t line_, column_, character_;
    std::string message_;
};

struct Recording {
    // A `# event: t=12.5 text` line (a marker the app or the user put in while recording).
    struct Event {
        double t_s = 0;       // NaN if the line had no readable t=
        std::string text;
        std::size_t line = 0; // where it was in the file
    };

    std::string source;                    // file name (or the name given to the string reader)
    RecordingMetadata metadata;            // in file order, unknown keys included
    std::vector<std::string> columns;      // header names, unknown ones included
    std::vector<std::vector<double>> data; // column-major: data[c][row]
    std::vector<Event> events;
    std::vector<std::string> comments;     // other '#' lines, without the '#'
    std::vector<std::string> warnings;     // e.g. the cut-off last line, each naming file and line

    // nullptr if there is no such column.
    const std::vector<double>* column(std::string_view name) const;
    // The first value of the key, if any.
    std::optional<std::string> meta(std::string_view key) const;
    std::size_t rows() const { return data.empty() ? 0 : data.front().size(); }
};

// Throws RecordingError naming the file (path, or rec.source when path is empty) and every
// missing column, e.g. "run.csv: missing column(s) R_meas_ohm, delta_meas_mm".
void requireColumns(const Recording& rec, std::initializer_list<std::string_view> names, const std::string& path = {});
void requireColumns(const Recording& rec, const std::vector<std::string>& names, const std::string& path = {});

} // namespace sma
