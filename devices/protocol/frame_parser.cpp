#include "devices/protocol/frame_parser.h"

#include <string_view>

#include "devices/protocol/crc8.h"

namespace sma::dev::proto {

bool FrameParser::push(char c) {
    ++stats_.bytes;
    switch (state_) {
    case State::Idle:
        if (c == '$') {
            state_ = State::InFrame;
            len_ = 0;
        } else {
            ++stats_.garbageBytes;
        }
        return false;
    case State::Skipping: // rest of an overlong or broken frame, up to the next '$' or '\n'
        if (c == '$') {
            state_ = State::InFrame;
            len_ = 0;
        } else if (c == '\n') {
            state_ = State::Idle;
        }
        return false;
    case State::InFrame:
        if (c == '$') { // the previous frame lost its tail: resynchronise here
            ++stats_.truncated;
            len_ = 0;
            return false;
        }
        if (c == '\n') {
            state_ = State::Idle;
            return finish();
        }
        if (c == '\r') { // allowed only directly before '\n'; checked in finish()
            if (len_ < buf_.size()) buf_[len_++] = c;
            return false;
        }
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E) {
            ++stats_.malformed;
            state_ = State::Skipping;
            return false;
        }
        // '$' and '\n' are not stored, so the frame's length is len_ + 2.
        if (len_ + 2 >= kMaxFrameBytes) {
            ++stats_.overlong;
            state_ = State::Skipping;
            return false;
        }
        buf_[len_++] = c;
        return false;
    }
    return false;
}

bool FrameParser::finish() {
    std::string_view line(buf_.data(), len_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find('\r') != std::string_view::npos) {
        ++stats_.malformed;
        return false;
    }
    std::size_t star = line.rfind('*');
    if (star == std::string_view::npos || line.size() - star != 3) {
        ++stats_.malformed;
        return false;
    }
    auto cc = parseHex(line.substr(star + 1));
    if (!cc) {
        ++stats_.malformed;
        return false;
    }
    std::string_view body = line.substr(0, star);
    if (crc8(body) != *cc) {
        ++stats_.crcErrors;
        return false;
    }
    if (!frame_.parseBody(body)) {
        ++stats_.malformed;
        return false;
    }
    ++stats_.frames;
    return true;
}

} // namespace sma::dev::proto
