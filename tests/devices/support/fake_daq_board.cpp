#include "fake_daq_board.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>

#include "devices/protocol/frame_parser.h"

namespace sma::dev::test {

using namespace proto;
using Clock = std::chrono::steady_clock;

FakeDaqBoard::FakeDaqBoard(Behaviour b) : b_(std::move(b)) {
    char name[128];
    if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    termios tio{};
    tcgetattr(slave_, &tio);
    cfmakeraw(&tio);
    tcsetattr(slave_, TCSANOW, &tio);
    slavePath_ = name;
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    setAdc(512, 400, 512);
    thread_ = std::thread([this] { run(); });
}

FakeDaqBoard::~FakeDaqBoard() {
    stop_ = true;
    thread_.join();
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
}

void FakeDaqBoard::setAdc(std::uint16_t a0, std::uint16_t a1, std::uint16_t a2) {
    adc_ = std::uint32_t(a0) | (std::uint32_t(a1) << 10) | (std::uint32_t(a2) << 20);
}

void FakeDaqBoard::die() { dead_ = true; }
void FakeDaqBoard::reboot() { reboot_ = true; }

void FakeDaqBoard::sendRaw(const std::string& bytes) {
    std::lock_guard<std::mutex> lock(mu_);
    outbox_ += bytes;
}

std::vector<HostCommand> FakeDaqBoard::commands() const {
    std::lock_guard<std::mutex> lock(mu_);
    return commands_;
}

int FakeDaqBoard::count(char cmd) const {
    std::lock_guard<std::mutex> lock(mu_);
    int n = 0;
    for (const auto& c : commands_) n += c.cmd == cmd ? 1 : 0;
    return n;
}

void FakeDaqBoard::emitMsg(const DeviceMessage& m) {
    if (silent_) return;
    std::lock_guard<std::mutex> lock(mu_);
    outbox_ += encodeDeviceMessage(seq_++, m);
}

void FakeDaqBoard::handle(const HostCommand& c, std::uint16_t seq) {
    switch (c.cmd) {
    case cmd::Hello:
        streaming_ = false;
        duty_ = 0;
        averaged_ = b_.averaging && c.arg && (*c.arg & kFeatureAveraged);
        if (b_.answerHello) {
            IdentityMsg id{seq, b_.name, b_.proto, "fake-1", 10, 1023, b_.hardMaxDuty, std::uint32_t(rateHz_), {}};
            if (b_.averaging && c.arg) id.features = *c.arg & kFeatureAveraged;
            emitMsg(id);
        }
        return;
    case cmd::Rate:
        if (*c.arg < 10 || *c.arg > 500 || 1000 % *c.arg) {
            emitMsg(NakMsg{seq, c.cmd, 3});
            return;
        }
        rateHz_ = int(*c.arg);
        emitMsg(AckMsg{seq, c.cmd, *c.arg, false});
        return;
    case cmd::Go:
        streaming_ = true;
        emitMsg(AckMsg{seq, c.cmd, std::uint32_t(rateHz_), false});
        return;
    case cmd::Stop:
        duty_ = 0;
        streaming_ = false;
        emitMsg(AckMsg{seq, c.cmd, 0, false});
        return;
    case cmd::Output: {
        const bool clamped = *c.arg > b_.hardMaxDuty;
        duty_ = std::uint16_t(clamped ? b_.hardMaxDuty : *c.arg);
        emitMsg(AckMsg{seq, c.cmd, duty_, clamped});
        return;
    }
    case cmd::Limit:
        emitMsg(AckMsg{seq, c.cmd, *c.arg, false});
        return;
    case cmd::Query:
        emitMsg(StatusMsg{});
        return;
    default:
        return;
    }
}

void FakeDaqBoard::run() {
    const auto start = Clock::now();
    bool bannerSent = false;
    FrameParser parser;
    auto nextSample = Clock::now();
    int sampleNo = 0;
    while (!stop_) {
        if (dead_) {
            ::close(master_);
            ::close(slave_);
            master_ = slave_ = -1;
            return;
        }
        pollfd p{master_, POLLIN, 0};
        poll(&p, 1, 1);
        char buf[512];
        ssize_t n = ::read(master_, buf, sizeof buf);
        for (ssize_t i = 0; i < n; ++i)
            if (parser.push(buf[i])) {
                const Frame& f = parser.frame();
                if (auto c = decodeHostCommand(f)) {
                    {
                        std::lock_guard<std::mutex> lock(mu_);
                        commands_.push_back(*c);
                    }
                    if (!silent_) handle(*c, f.seq());
                }
            }
        const auto now = Clock::now();
        if (!bannerSent && b_.banner && now - start >= std::chrono::milliseconds(b_.bannerDelay_ms)) {
            bannerSent = true;
            emitMsg(BannerMsg{b_.name, b_.proto, "fake-1"});
        }
        if (reboot_.exchange(false)) {
            streaming_ = false;
            duty_ = 0;
            seq_ = 0;
            emitMsg(BannerMsg{b_.name, b_.proto, "fake-1"});
        }
        if (streaming_ && now >= nextSample) {
            nextSample = now + std::chrono::microseconds(1000000 / rateHz_);
            tick_ms_ += std::uint32_t(1000 / rateHz_);
            ++sampleNo;
            const std::uint32_t a = adc_;
            const std::array<std::uint16_t, 3> adc{std::uint16_t(a & 0x3FF), std::uint16_t((a >> 10) & 0x3FF),
                                                   std::uint16_t((a >> 20) & 0x3FF)};
            const SampleMsg s{tick_ms_, adc, duty_};
            const AveragedSampleMsg pm{tick_ms_,
                                      {std::uint16_t(adc[0] * 10 + 5), std::uint16_t(adc[1] * 10 + 5),
                                       std::uint16_t(adc[2] * 10 + 5)},
                                      duty_, 16};
            const bool avg = averaged_;
            if (b_.garbageEvery && sampleNo % b_.garbageEvery == 0) sendRaw("\x01#garbage~\n");
            if (b_.floodBytesPerSample > 0) {
                std::string junk(std::size_t(b_.floodBytesPerSample), 'x');
                for (std::size_t i = 0; i < junk.size(); i += 61) junk[i] = '$';
                junk += '\n';
                sendRaw(junk);
            }
            if (b_.dropEvery && sampleNo % b_.dropEvery == 0) {
                ++seq_;
            } else if (b_.corruptEvery && sampleNo % b_.corruptEvery == 0) {
                std::string text = avg ? encodeDeviceMessage(seq_++, pm) : encodeDeviceMessage(seq_++, s);
                text[6] = text[6] == '0' ? '1' : '0';
                sendRaw(text);
            } else if (!silent_) {
                if (avg) emitMsg(pm);
                else emitMsg(s);
                ++samplesSent_;
            }
        } else if (!streaming_) {
            nextSample = now;
        }
        std::string out;
        {
            std::lock_guard<std::mutex> lock(mu_);
            out.swap(outbox_);
        }
        if (!out.empty()) {
            std::size_t off = 0;
            while (off < out.size() && !stop_) {
                ssize_t w = ::write(master_, out.data() + off, out.size() - off);
                if (w > 0) off += std::size_t(w);
                else std::this_thread::sleep_for(std::chrono::microseconds(200));
            }
        }
    }
}

} // namespace sma::dev::test
