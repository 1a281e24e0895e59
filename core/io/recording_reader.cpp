#include "io/recording_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "io/input_file.h"

namespace sma {
namespace {

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
    while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
    return s;
}

bool isKeyChar(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
}

// A cell as it may be shown in a message: printable, at most ~40 characters.
std::string quoteCell(std::string_view cell) {
    std::string s = "'";
    std::size_t n = 0;
    for (char ch : cell) {
        if (++n > 40) {
            s += "...";
            break;
        }
        const auto u = static_cast<unsigned char>(ch);
        if (u >= 0x20 && u < 0x7f) {
            s += ch;
        } else {
            static constexpr char hex[] = "0123456789abcdef";
            s += "\\x";
            s += hex[u >> 4];
            s += hex[u & 15];
        }
    }
    return s + "'";
}

// A name as it may be shown in a message (quoteCell without the quotes).
std::string shown(std::string_view name) {
    const std::string q = quoteCell(name);
    return q.substr(1, q.size() - 2);
}

class Parser {
public:
    explicit Parser(std::string source) { rec_.source = std::move(source); }

public:
    [[noreturn]] void lineTooLong(std::size_t atLeast) {
        ++lineNo_;
        fail(0, 0, "line is longer than " + std::to_string(kMaxRecordingLineBytes >> 20) + " MB (at least " +
                       std::to_string(atLeast) + " bytes without a line break); not a recording");
    }

    void line(std::string_view raw, bool terminated) {
        if (raw.size() > kMaxRecordingLineBytes) lineTooLong(raw.size());
        ++lineNo_;
        if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
        if (lineNo_ == 1 && raw.substr(0, 3) == "\xEF\xBB\xBF") raw.remove_prefix(3); // UTF-8 BOM
        const std::string_view t = trim(raw);
        if (t.empty()) return;
        if (t.front() == '#')
            hashLine(t.substr(1));
        else if (!haveHeader_)
            header(raw);
        else
            row(raw, terminated);
    }

    Recording finish() {
        if (!haveHeader_)
            throw RecordingError(rec_.source, 0, 0, 0,
                                 lineNo_ == 0 ? "the file is empty (no header row)"
                                              : "no header row (every line is blank or starts with '#')");
        if (const auto v = rec_.meta(recording_keys::formatVersion)) {
            int version = 0;
            const std::string_view s = trim(*v);
            const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), version);
            if (ec != std::errc() || p != s.data() + s.size())
                warn(0, "format_version " + quoteCell(*v) + " is not an integer; reading as version 1");
            else if (version > kRecordingFormatVersion)
                warn(0, "format_version " + std::to_string(version) + " is newer than this reader's " +
                            std::to_string(kRecordingFormatVersion) + "; unknown parts are kept as they are");
        }
        return std::move(rec_);
    }

private:
    void warn(std::size_t line, const std::string& msg) {
        // Appended piece by piece: GCC 12 reports a false -Wrestrict for "literal" + std::string&&.
        std::string where = rec_.source;
        if (line) {
            where += ':';
            where += std::to_string(line);
        }
        rec_.warnings.push_back(where + ": " + msg);
    }

    [[noreturn]] void fail(std::size_t column, std::size_t character, const std::string& msg) const {
        throw RecordingError(rec_.source, lineNo_, column, character, msg);
    }

    std::string columnLabel(std::size_t c) const {
        return "column " + std::to_string(c + 1) + " (" + shown(rec_.columns[c]) + ")";
    }

    void hashLine(std::string_view body) {
        body = trim(body);
        const std::size_t colon = body.find(':');
        const std::string_view key = colon == std::string_view::npos ? std::string_view() : body.substr(0, colon);
        bool isKey = !key.empty();
        for (char c : key) isKey = isKey && isKeyChar(c);
        if (!isKey) {
            rec_.comments.emplace_back(body);
            return;
        }
        const std::string_view value = trim(body.substr(colon + 1));
        if (key == recording_keys::event) {
            event(value);
        } else if (!haveHeader_) {
            if (!metaSeen_.emplace(key).second)
                warn(lineNo_, "metadata key '" + shown(key) + "' repeats; meta() returns the first value");
            rec_.metadata.emplace_back(std::string(key), std::string(value));
        } else {
            rec_.comments.emplace_back(body);
        }
    }

    void event(std::string_view value) {
        Recording::Event e;
        e.line = lineNo_;
        e.t_s = std::numeric_limits<double>::quiet_NaN();
        bool timed = false;
        if (value.substr(0, 2) == "t=") {
            std::size_t end = 2;
            while (end < value.size() && !isBlank(value[end])) ++end;
            double t = 0;
            if (parseRecordingNumber(value.substr(2, end - 2), t) == NumberParse::Ok && !std::isnan(t)) {
                e.t_s = t;
                e.text = std::string(trim(value.substr(end)));
                timed = true;
            }
        }
        if (!timed) {
            e.text = std::string(value);
            warn(lineNo_, "event without a readable time (expected '# event: t=<seconds> <text>'); kept with t = nan");
        }
        rec_.events.push_back(std::move(e));
    }

    void header(std::string_view raw) {
        haveHeader_ = true;
        headerLine_ = lineNo_;
        std::size_t start = 0;
        for (;;) {
            const std::size_t comma = raw.find(',', start);
            std::string_view cell = raw.substr(start, comma == std::string_view::npos ? raw.npos : comma - start);
            cell = trim(cell);
            if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"')
                cell = trim(cell.substr(1, cell.size() - 2));
            const std::size_t index = rec_.columns.size();
            std::string name(cell);
            if (name.empty()) {
                name = "column_" + std::to_string(index + 1);
                warn(lineNo_, "column " + std::to_string(index + 1) + " has no name; calling it " + name);
            }
            if (index == kMaxRecordingColumns)
                fail(index + 1, start + 1,
                     "the header has more than " + std::to_string(kMaxRecordingColumns) +
                         " columns (a recording has a few dozen)");
            if (const auto [it, fresh] = seen_.emplace(name, index); !fresh)
                fail(index + 1, start + 1,
                     "column " + std::to_string(index + 1) + " (" + shown(name) + ") repeats the name of column " +
                         std::to_string(it->second + 1));
            rec_.columns.push_back(std::move(name));
            if (comma == std::string_view::npos) break;
            start = comma + 1;
        }
        renameOldColumns();
        rec_.data.resize(rec_.columns.size());
        values_.resize(rec_.columns.size());
        for (std::size_t c = 0; c < rec_.columns.size(); ++c)
            if (rec_.columns[c] == recording_columns::time) timeColumn_ = static_cast<long>(c);
    }

    // A column of an older recording whose name did not end in its unit reads under its new name
    // (recording_format.h, kRenamedColumns), unless the file has the new name too.
    void renameOldColumns() {
        for (std::string& name : rec_.columns) {
            const std::string_view now = currentColumnName(name);
            if (now != name && !seen_.count(std::string(now))) name = std::string(now);
        }
    }

    void row(std::string_view raw, bool terminated) {
        // Only the last line can lack its end of line; when it does, the file was cut there.
        std::string problem;
        std::size_t problemColumn = 0, problemChar = 0;
        const std::size_t n = rec_.columns.size();
        std::size_t cells = 1;
        for (char ch : raw) cells += ch == ',';
        if (cells != n) {
            problem = std::to_string(cells) + (cells == 1 ? " cell" : " cells") + " but the header (line " +
                      std::to_string(headerLine_) + ") has " + std::to_string(n) + (n == 1 ? " column" : " columns");
        } else {
            std::size_t start = 0;
            for (std::size_t c = 0; c < n && problem.empty(); ++c) {
                const std::size_t comma = raw.find(',', start);
                const std::string_view cell =
                    raw.substr(start, comma == std::string_view::npos ? raw.npos : comma - start);
                double v = 0;
                const NumberParse r = parseRecordingNumber(cell, v);
                if (r != NumberParse::Ok) {
                    problem = columnLabel(c) + ": " + quoteCell(trim(cell)) +
                              (r == NumberParse::OutOfRange ? " is out of range" : " is not a number");
                } else if (static_cast<long>(c) == timeColumn_) {
                    if (std::isnan(v) || std::isinf(v))
                        problem = columnLabel(c) + ": the time must be a finite number, not " + quoteCell(trim(cell));
                    else if (haveTime_ && v < lastTime_)
                        problem = columnLabel(c) + ": time " + quoteCell(trim(cell)) + " goes back from line " +
                                  std::to_string(lastTimeLine_) + " (times must not decrease)";
                }
                if (!problem.empty()) {
                    problemColumn = c + 1;
                    problemChar = start + 1;
                }
                values_[c] = v;
                start = comma + 1;
            }
        }
        if (!terminated) {
            if (!problem.empty()) {
                warn(lineNo_, "the last line is cut off (no end of line) and was dropped: " + problem);
                return;
            }
            if (rec_.meta(recording_keys::formatVersion)) {
                warn(lineNo_, "the last line has no end of line, so it was cut off while being written; dropped");
                return;
            }
        } else if (!problem.empty()) {
            fail(problemColumn, problemChar, problem);
        }
        for (std::size_t c = 0; c < n; ++c) rec_.data[c].push_back(values_[c]);
        if (timeColumn_ >= 0) {
            haveTime_ = true;
            lastTime_ = values_[static_cast<std::size_t>(timeColumn_)];
            lastTimeLine_ = lineNo_;
        }
    }

    Recording rec_;
    std::size_t lineNo_ = 0, headerLine_ = 0, lastTimeLine_ = 0;
    bool haveHeader_ = false, haveTime_ = false;
    long timeColumn_ = -1;
    double lastTime_ = 0;
    std::vector<double> values_;
    std::unordered_set<std::string> metaSeen_;          // metadata keys (the same, for repeated keys)
    std::unordered_map<std::string, std::size_t> seen_; // header names (a linear-time repeat check)
};

} // namespace

Recording readRecording(std::istream& in, const std::string& sourceName) {
    // Read in blocks and split at line breaks, so a line is checked against the limit as it
    // arrives (std::getline would first build the whole line, however long).
    Parser parser(sourceName);
    std::vector<char> block(1 << 16);
    std::string carry; // the start of a line that continues in the next block
    for (;;) {
        in.read(block.data(), std::streamsize(block.size()));
        const std::size_t got = std::size_t(in.gcount());
        if (got == 0) break;
        std::string_view rest(block.data(), got);
        while (!rest.empty()) {
            const std::size_t nl = rest.find('\n');
            const std::string_view part = rest.substr(0, nl);
            if (carry.size() + part.size() > kMaxRecordingLineBytes) parser.lineTooLong(carry.size() + part.size());
            if (nl == std::string_view::npos) {
                carry.append(part);
                break;
            }
            if (carry.empty()) {
                parser.line(part, true);
            } else {
                carry.append(part);
                parser.line(carry, true);
                carry.clear();
            }
            rest.remove_prefix(nl + 1);
        }
    }
    if (in.bad()) throw RecordingError(sourceName, 0, 0, 0, "read error");
    if (!carry.empty()) parser.line(carry, false); // no '\n' after the last line
    return parser.finish();
}

Recording readRecordingFromString(std::string_view text, const std::string& sourceName) {
    Parser parser(sourceName);
    while (!text.empty()) {
        const std::size_t nl = text.find('\n');
        if (nl == std::string_view::npos) {
            parser.line(text, false);
            break;
        }
        parser.line(text.substr(0, nl), true);
        text.remove_prefix(nl + 1);
    }
    return parser.finish();
}

Recording readRecording(const std::string& path) {
    std::ifstream in;
    try {
        in = openInputFile(path, InputKind::Recording);
    } catch (const InputFileError& e) {
        // The message starts with the path; RecordingError adds it again.
        std::string msg = e.what();
        if (msg.rfind(path + ": ", 0) == 0) msg.erase(0, path.size() + 2);
        throw RecordingError(path, 0, 0, 0, msg);
    }
    return readRecording(in, path);
}

} // namespace sma
