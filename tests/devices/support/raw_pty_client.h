#pragma once
// A bare-bones host on a serial pty for firmware tests that must control every
// byte (silence, corrupted frames) - what the real driver never does on purpose.
#include <string>
#include <vector>

#include "devices/protocol/daq_messages.h"
#include "devices/protocol/frame_parser.h"

namespace sma::dev::test {

class RawPtyClient {
public:
    explicit RawPtyClient(const std::string& path);
    ~RawPtyClient();
    bool ok() const { return fd_ >= 0; }
    void send(const std::string& bytes);
    void command(char cmd, std::optional<std::uint32_t> arg = std::nullopt);
    // Reads for ms milliseconds; returns the decoded device messages with their sequence numbers.
    std::vector<std::pair<std::uint16_t, proto::DeviceMessage>> read(int ms);
    // Reads for ms milliseconds; returns the bytes as they came (frames the parser does not know).
    std::string readText(int ms);
    const proto::LinkStats& stats() const { return parser_.stats(); }

private:
    int fd_ = -1;
    std::uint16_t seq_ = 0;
    proto::FrameParser parser_;
};

} // namespace sma::dev::test
