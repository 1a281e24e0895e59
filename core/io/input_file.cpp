#include "io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace sma {

namespace {

const char* fileType(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO (named pipe)";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

std::string megabytes(std::uint64_t bytes) {
    const double mb = double(bytes) / double(1 << 20);
    char buf[32];
    std::snprintf(buf, sizeof buf, mb < 10 ? "%.2f MB" : "%.0f MB", mb);
    return buf;
}

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

// Opens without blocking (a FIFO would wait for a writer), checks type and size on the open file.
void openChecked(const std::string& path, InputKind kind, Fd& f, std::uint64_t& size) {
    f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (f.fd < 0) throw InputFileError(path + ": cannot open " + describe(kind) + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(f.fd, &st) != 0) throw InputFileError(path + ": cannot read: " + std::strerror(errno));
    if (!S_ISREG(st.st_mode))
        throw InputFileError(path + ": is " + fileType(st.st_mode) + ", not a file; " + describe(kind) +
                             " must be a regular file");
    size = std::uint64_t(st.st_size);
    const std::uint64_t max = maxInputBytes(kind);
    if (max && size > max)
        throw InputFileError(path + ": " + megabytes(size) + " is larger than " + describe(kind) + " may be (" +
                             megabytes(max) + ")");
}

} // namespace

const char* describe(InputKind kind) {
    switch (kind) {
    case InputKind::ParameterSet: return "a parameter set";
    case InputKind::Waveform: return "a waveform";
    case InputKind::RigFile: return "a rig file";
    case InputKind::SessionFile: return "a session file";
    case InputKind::Recording: return "a recording";
    case InputKind::ControlGains: return "a gains file";
    case InputKind::NeuralNet: return "a neural-net file";
    }
    return "an input file";
}

std::uint64_t maxInputBytes(InputKind kind) { return kind == InputKind::Recording ? 0 : kMaxDocumentBytes; }

std::string readInputFile(const std::string& path, InputKind kind) {
    Fd f;
    std::uint64_t size = 0;
    openChecked(path, kind, f, size);
    const std::uint64_t max = maxInputBytes(kind);
    std::string text;
    text.reserve(std::size_t(size));
    char buf[64 * 1024];
    for (;;) {
        const ssize_t n = ::read(f.fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw InputFileError(path + ": read failed: " + std::strerror(errno));
        }
        if (n == 0) break;
        text.append(buf, std::size_t(n));
        if (max && text.size() > max)
            throw InputFileError(path + ": grew past the " + megabytes(max) + " " + describe(kind) +
                                 " may be while it was read");
    }
    return text;
}

std::ifstream openInputFile(const std::string& path, InputKind kind) {
    {
        Fd f;
        std::uint64_t size = 0;
        openChecked(path, kind, f, size);
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputFileError(path + ": cannot open " + describe(kind) + ": " + std::strerror(errno));
    return in;
}

std::string quoteExcerpt(std::string_view text, std::size_t max) {
    // Appended piece by piece: GCC 12 reports a false -Wrestrict for "literal" + std::string&&.
    std::string quoted = "'";
    if (text.size() <= max) {
        quoted += excerpt(text, max);
        quoted += "'";
        return quoted;
    }
    quoted += excerpt(text.substr(0, max), max);
    quoted += "...' (";
    quoted += std::to_string(text.size());
    quoted += " characters)";
    return quoted;
}

std::string excerpt(std::string_view text, std::size_t max) {
    std::string s;
    std::size_t n = 0;
    for (char ch : text) {
        if (++n > max) break;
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
    if (text.size() <= max) return s;
    return s + "... (" + std::to_string(text.size()) + " characters)";
}

} // namespace sma
