#pragma once
// Writes a recording incrementally (docs/recording-format.md), crash-safe:
//  * rows are formatted into a buffer reserved at open (std::to_chars, no locale, no allocation per
//    row) and written to the file whenever a second (steady clock) has passed since the last write,
//    when the buffer fills, and on flush(). What has been written sits in the kernel's page cache,
//    so a killed process (even SIGKILL) loses at most the last second of rows;
//  * close() writes the rest and fsyncs, so a closed recording also survives a power loss;
//  * whole rows are written, so the file ends mid-row only if the machine itself dies mid-write;
//    the reader then drops the cut line with a warning.
//  * a full disk cannot hide the stop: kClosingReserve bytes past the end of the file are kept
//    allocated (fallocate, FALLOC_FL_KEEP_SIZE) ahead of every write. When the disk cannot give
//    the space for the next rows plus that reserve, the write fails with "disk full" before the
//    reserve is touched (those pending rows are dropped), and from then on only the closing
//    lines are written - the stop event and the 0 V row go into the reserve (diskFull()).
//    On a file system without fallocate (a pipe, /dev/null, some network mounts) no reserve is
//    kept and a full disk is an ordinary write failure.
// If rows can stop coming for a while (a paused run), call flushIfDue() from a timer.
#include <chrono>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/recording_format.h"

namespace sma {

class RecordingWriter {
public:
    RecordingWriter() = default;
    // = open(path, metadata, columns)
    RecordingWriter(const std::string& path, const RecordingMetadata& metadata, const std::vector<std::string>& columns);
    ~RecordingWriter(); // close(), errors swallowed (call close() to see them)
    RecordingWriter(RecordingWriter&& other) noexcept;
    RecordingWriter& operator=(RecordingWriter&& other) noexcept;
    RecordingWriter(const RecordingWriter&) = delete;
    RecordingWriter& operator=(const RecordingWriter&) = delete;

    // Creates (truncates) the file and writes the metadata lines and the header row. format_version is
    // put first if the metadata lacks it. Throws std::invalid_argument for a bad key or column name
    // (empty, repeated, containing ',', '"', a line break, or starting with '#') and std::runtime_error
    // naming the path if the file cannot be created or written.
    void open(const std::string& path, const RecordingMetadata& metadata, const std::vector<std::string>& columns);

    // One row, n must equal the column count (std::invalid_argument otherwise). Allocation-free.
    void appendRow(const double* values, std::size_t n);
    void appendRow(std::span<const double> values) { appendRow(values.data(), values.size()); }
    // `# event: t=<t_s> <text>` (line breaks in text become spaces); written at once.
    void appendEvent(double t_s, std::string_view text);
    // `# <text>`; written at once.
    void appendComment(std::string_view text);

    void flush();       // write the buffer to the file now
    bool flushIfDue();  // flush if a second has passed since the last one; true if it wrote
    void close();       // flush + fsync + close; harmless when not open

    bool isOpen() const { return fd_ >= 0; }
    const std::string& path() const { return path_; }
    const std::vector<std::string>& columns() const { return columns_; }
    std::size_t rowsWritten() const { return rows_; }
    std::size_t bufferCapacity() const { return buffer_.size(); } // fixed at open
    // The disk had no room for more rows: what is written now goes into the closing reserve.
    bool diskFull() const { return diskFull_; }
    bool hasClosingReserve() const { return reserveEnd_ > 0; }

    static constexpr std::chrono::milliseconds kFlushInterval{1000};
    // Room for the closing lines: a few events and a 0 V row (a row is at most ~0.7 kB).
    static constexpr std::size_t kClosingReserve = 16 * 1024;

private:
    void writeAll(const char* data, std::size_t n);
    void reserveAhead(std::size_t n); // the space for n more bytes plus the closing reserve
    void writeLine(std::string line);
    void requireOpen(const char* what) const;

    int fd_ = -1;
    std::string path_;
    std::vector<std::string> columns_;
    std::vector<char> buffer_;  // pending text in [0, used_); sized at open, never grown
    std::size_t used_ = 0;
    std::size_t maxRowChars_ = 0;
    std::size_t rows_ = 0;
    std::chrono::steady_clock::time_point lastFlush_{};
    std::size_t size_ = 0;       // bytes written
    std::size_t reserveEnd_ = 0; // the file's space is allocated up to here (0: no reserve kept)
    bool diskFull_ = false;
};

} // namespace sma
