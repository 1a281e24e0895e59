#include "raw_pty_client.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>

namespace sma::dev::test {

RawPtyClient::RawPtyClient(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) return;
    termios tio{};
    tcgetattr(fd_, &tio);
    cfmakeraw(&tio);
    tcsetattr(fd_, TCSANOW, &tio);
}

RawPtyClient::~RawPtyClient() {
    if (fd_ >= 0) ::close(fd_);
}

void RawPtyClient::send(const std::string& bytes) {
    std::size_t off = 0;
    while (off < bytes.size()) {
        ssize_t n = ::write(fd_, bytes.data() + off, bytes.size() - off);
        if (n > 0) off += std::size_t(n);
        else if (n < 0 && errno != EAGAIN) return;
    }
}

void RawPtyClient::command(char cmd, std::optional<std::uint32_t> arg) {
    send(proto::encodeHostCommand(++seq_, {cmd, arg}));
}

std::string RawPtyClient::readText(int ms) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    char buf[1024];
    while (std::chrono::steady_clock::now() < end) {
        pollfd p{fd_, POLLIN, 0};
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
        if (poll(&p, 1, int(std::max<long>(1, left.count()))) <= 0) continue;
        const ssize_t n = ::read(fd_, buf, sizeof buf);
        if (n > 0) out.append(buf, std::size_t(n));
    }
    return out;
}

std::vector<std::pair<std::uint16_t, proto::DeviceMessage>> RawPtyClient::read(int ms) {
    std::vector<std::pair<std::uint16_t, proto::DeviceMessage>> out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    char buf[1024];
    while (std::chrono::steady_clock::now() < end) {
        pollfd p{fd_, POLLIN, 0};
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
        if (poll(&p, 1, int(std::max<long>(1, left.count()))) <= 0) continue;
        ssize_t n = ::read(fd_, buf, sizeof buf);
        if (n <= 0) {
            if (p.revents & (POLLHUP | POLLERR)) break;
            continue;
        }
        parser_.feed(buf, std::size_t(n), [&](const proto::Frame& f) {
            if (auto m = proto::decodeDeviceMessage(f)) out.emplace_back(f.seq(), *m);
        });
    }
    return out;
}

} // namespace sma::dev::test
