#pragma once
// The one rule for opening a file that a user (or a file) names: every reader - parameter sets,
// waveforms and their CSV "file", rig files, session files, recordings and the `# params:` file a
// recording names - opens through here, so none of them can be fed a device, a FIFO or a
// multi-gigabyte file and grow without bound.
//  * a regular file only: a directory, a FIFO, a socket or a device is refused by name, before
//    anything is read (the open does not block on a FIFO: O_NONBLOCK);
//  * a size limit per kind: documents read whole (parameter sets, waveforms, rig files, session
//    files) at most kMaxDocumentBytes (16 MiB) - checked on the open file, and again while
//    reading, so a file that grows meanwhile is cut off with the same message; recordings have no
//    size limit (they are streamed; their lines and columns are bounded by the reader);
//  * messages name the path and what it is, and quote at most kMaxQuoteChars of any text.
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sma {

enum class InputKind { ParameterSet, Waveform, RigFile, SessionFile, Recording, ControlGains, NeuralNet };

inline constexpr std::uint64_t kMaxDocumentBytes = 16ull << 20;
inline constexpr std::size_t kMaxQuoteChars = 80;

const char* describe(InputKind kind);          // "a parameter set", "a waveform", ...
std::uint64_t maxInputBytes(InputKind kind);   // 0: no limit (streamed)

// What the file rule refused (the message starts with the path).
class InputFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The whole file as text, after the checks above. Throws InputFileError.
std::string readInputFile(const std::string& path, InputKind kind);
// An open stream on the file, after the checks above (for the streamed kinds). Throws InputFileError.
std::ifstream openInputFile(const std::string& path, InputKind kind);

// text as it may appear in a message: printable ASCII (others as \xNN), at most max characters,
// then "..." and the full length: 'abc...' (10485760 characters).
std::string quoteExcerpt(std::string_view text, std::size_t max = kMaxQuoteChars);
// The same without the quotes (for a key or a name inside a message).
std::string excerpt(std::string_view text, std::size_t max = kMaxQuoteChars);

} // namespace sma
