#include "io/recording_writer.h"

#include <fcntl.h>
#include <linux/falloc.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace sma {
namespace {

std::string singleLine(std::string_view text) {
    std::string s(text);
    std::replace(s.begin(), s.end(), '\n', ' ');
    std::replace(s.begin(), s.end(), '\r', ' ');
    return s;
}

void checkKey(const std::string& key) {
    bool ok = !key.empty() && key != recording_keys::event;
    for (char c : key)
        ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.');
    if (!ok)
        throw std::invalid_argument("RecordingWriter: metadata key '" + singleLine(key) +
                                    "' must be letters, digits, '_', '-' or '.' and not 'event'");
}

void checkColumns(const std::vector<std::string>& columns) {
    if (columns.empty()) throw std::invalid_argument("RecordingWriter: no columns");
    for (std::size_t i = 0; i < columns.size(); ++i) {
        const std::string& c = columns[i];
        const bool bad = c.empty() || c.front() == '#' || c.front() == ' ' || c.back() == ' ' ||
                         c.find_first_of(",\"\n\r\t") != std::string::npos;
        if (bad)
            throw std::invalid_argument("RecordingWriter: column " + std::to_string(i + 1) + " name '" +
                                        singleLine(c) +
                                        "' is empty, starts with '#', has outer blanks or contains , \" or a line break");
        for (std::size_t j = 0; j < i; ++j)
            if (columns[j] == c)
                throw std::invalid_argument("RecordingWriter: column " + std::to_string(i + 1) + " (" + c +
                                            ") repeats column " + std::to_string(j + 1));
    }
}

} // namespace

RecordingWriter::RecordingWriter(const std::string& path, const RecordingMetadata& metadata,
                                 const std::vector<std::string>& columns) {
    open(path, metadata, columns);
}

RecordingWriter::~RecordingWriter() {
    try {
        close();
    } catch (...) {
        // A destructor must not throw; close() explicitly to learn about a failed final write.
    }
}

RecordingWriter::RecordingWriter(RecordingWriter&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)), columns_(std::move(o.columns_)),
      buffer_(std::move(o.buffer_)), used_(std::exchange(o.used_, 0)), maxRowChars_(o.maxRowChars_),
      rows_(o.rows_), lastFlush_(o.lastFlush_), size_(o.size_), reserveEnd_(o.reserveEnd_), diskFull_(o.diskFull_) {}

RecordingWriter& RecordingWriter::operator=(RecordingWriter&& o) noexcept {
    if (this != &o) {
        try {
            close();
        } catch (...) {
        }
        fd_ = std::exchange(o.fd_, -1);
        path_ = std::move(o.path_);
        columns_ = std::move(o.columns_);
        buffer_ = std::move(o.buffer_);
        used_ = std::exchange(o.used_, 0);
        maxRowChars_ = o.maxRowChars_;
        rows_ = o.rows_;
        lastFlush_ = o.lastFlush_;
        size_ = o.size_;
        reserveEnd_ = o.reserveEnd_;
        diskFull_ = o.diskFull_;
    }
    return *this;
}

void RecordingWriter::open(const std::string& path, const RecordingMetadata& metadata,
                           const std::vector<std::string>& columns) {
    close();
    checkColumns(columns);
    for (const auto& kv : metadata) checkKey(kv.first);

    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(path + ": cannot create recording: " + std::strerror(errno));
    fd_ = fd;
    path_ = path;
    columns_ = columns;
    rows_ = 0;
    size_ = 0;
    reserveEnd_ = 0;
    diskFull_ = false;
    maxRowChars_ = columns.size() * (kMaxRecordingNumberChars + 1) + 1;
    buffer_.assign(std::max<std::size_t>(64 * 1024, 4 * maxRowChars_), '\0');
    used_ = 0;

    std::string head;
    const bool hasVersion = std::any_of(metadata.begin(), metadata.end(),
                                        [](const auto& kv) { return kv.first == recording_keys::formatVersion; });
    if (!hasVersion) head += "# format_version: " + std::to_string(kRecordingFormatVersion) + "\n";
    for (const auto& [key, value] : metadata) head += "# " + key + ": " + singleLine(value) + "\n";
    for (std::size_t i = 0; i < columns.size(); ++i) head += (i ? "," : "") + columns[i];
    head += '\n';
    try {
        // The first reservation also tells whether the file system can keep one.
        if (::fallocate(fd_, FALLOC_FL_KEEP_SIZE, 0, off_t(head.size() + kClosingReserve)) == 0)
            reserveEnd_ = head.size() + kClosingReserve;
        else if (errno == ENOSPC || errno == EDQUOT || errno == EFBIG)
            throw std::runtime_error(path + ": cannot create recording: disk full (" + std::strerror(errno) + ")");
        writeAll(head.data(), head.size()); // the header is on disk before the first row
    } catch (...) {
        ::close(fd_);
        fd_ = -1;
        throw;
    }
    lastFlush_ = std::chrono::steady_clock::now();
}

void RecordingWriter::requireOpen(const char* what) const {
    if (fd_ < 0) throw std::logic_error(std::string("RecordingWriter::") + what + ": no recording is open");
}

void RecordingWriter::appendRow(const double* values, std::size_t n) {
    requireOpen("appendRow");
    if (n != columns_.size())
        throw std::invalid_argument(path_ + ": appendRow got " + std::to_string(n) + " values for " +
                                    std::to_string(columns_.size()) + " columns");
    if (buffer_.size() - used_ < maxRowChars_) flush();
    char* p = buffer_.data() + used_;
    char* const end = buffer_.data() + buffer_.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (i) *p++ = ',';
        p = formatRecordingNumber(p, end, values[i]);
    }
    *p++ = '\n';
    used_ = static_cast<std::size_t>(p - buffer_.data());
    ++rows_;
    flushIfDue();
}

void RecordingWriter::writeLine(std::string line) {
    flush(); // keep the file in order: pending rows first
    line += '\n';
    writeAll(line.data(), line.size());
}

void RecordingWriter::appendEvent(double t_s, std::string_view text) {
    requireOpen("appendEvent");
    char num[kMaxRecordingNumberChars + 1];
    char* e = formatRecordingNumber(num, num + sizeof num, t_s);
    writeLine("# event: t=" + std::string(num, static_cast<std::size_t>(e - num)) + " " + singleLine(text));
}

void RecordingWriter::appendComment(std::string_view text) {
    requireOpen("appendComment");
    writeLine("# " + singleLine(text));
}

bool RecordingWriter::flushIfDue() {
    if (fd_ < 0) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now - lastFlush_ < kFlushInterval) return false;
    flush();
    return true;
}

void RecordingWriter::flush() {
    if (fd_ < 0) return;
    const std::size_t n = used_;
    used_ = 0; // drop the text even if the write fails, so a full disk cannot grow the buffer
    lastFlush_ = std::chrono::steady_clock::now();
    if (n) writeAll(buffer_.data(), n);
}

void RecordingWriter::reserveAhead(std::size_t n) {
    if (reserveEnd_ == 0 || diskFull_ || size_ + n + kClosingReserve <= reserveEnd_) return;
    // Reserve a little more than needed, so this is one call per ~64 kB rather than per flush.
    const std::size_t want = n + kClosingReserve + 64 * 1024;
    if (::fallocate(fd_, FALLOC_FL_KEEP_SIZE, off_t(size_), off_t(want)) == 0) {
        reserveEnd_ = size_ + want;
        return;
    }
    const int err = errno;
    if (err == ENOSPC || err == EDQUOT || err == EFBIG) {
        diskFull_ = true;
        throw std::runtime_error(path_ + ": write failed: disk full (" + std::strerror(err) +
                                 "); the last rows were dropped, the space kept for the closing lines is used now");
    }
    reserveEnd_ = 0; // the file system stopped offering it: carry on without a reserve
}

void RecordingWriter::writeAll(const char* data, std::size_t n) {
    reserveAhead(n);
    while (n > 0) {
        const ssize_t w = ::write(fd_, data, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
        }
        data += w;
        n -= static_cast<std::size_t>(w);
        size_ += static_cast<std::size_t>(w);
    }
}

void RecordingWriter::close() {
    if (fd_ < 0) return;
    std::string error;
    try {
        flush();
    } catch (const std::exception& e) {
        error = e.what();
    }
    // Give the unused reserve past the end back to the file system.
    if (reserveEnd_ > 0) {
        const off_t end = ::lseek(fd_, 0, SEEK_CUR);
        if (end >= 0 && std::size_t(end) < reserveEnd_)
            (void)::fallocate(fd_, FALLOC_FL_PUNCH_HOLE | FALLOC_FL_KEEP_SIZE, end, off_t(reserveEnd_ - std::size_t(end)));
    }
    // EINVAL: the target cannot be synced (a pipe, /dev/null); nothing to make durable then.
    if (::fsync(fd_) != 0 && errno != EINVAL && error.empty())
        error = path_ + ": fsync failed: " + std::strerror(errno);
    if (::close(fd_) != 0 && error.empty()) error = path_ + ": close failed: " + std::strerror(errno);
    fd_ = -1;
    if (!error.empty()) throw std::runtime_error(error);
}

} // namespace sma
