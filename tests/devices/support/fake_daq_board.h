#pragma once
// A software stand-in for the Arduino DAQ on a pty, speaking PROTOCOL.md from
// its own thread, with knobs to misbehave: garbage, corrupted frames, lost
// frames, silence, a wrong identity, or dying like an unplugged board. It lets
// the driver's error handling be tested fast and deterministically; the real
// firmware is tested in simavr (simavr_daq_test.cpp).
#include <atomic>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "devices/protocol/daq_messages.h"

namespace sma::dev::test {

class FakeDaqBoard {
public:
    struct Behaviour {
        bool banner = true;
        int bannerDelay_ms = 20;
        bool answerHello = true;
        std::string name = proto::kDeviceName;
        std::uint32_t proto = proto::kProtocolVersion;
        int garbageEvery = 0;     // every n-th sample preceded by junk bytes
        int corruptEvery = 0;     // every n-th sample sent with a wrong CRC
        int dropEvery = 0;        // every n-th sample not sent (its number is used)
        int floodBytesPerSample = 0; // junk (with stray '$') sent before every sample
        std::uint32_t hardMaxDuty = 512;
        // Firmware 1.1: grants kFeatureAveraged when the hello asks and then streams P frames
        // (each channel's count + 0.5, n = 16). false: firmware 1.0, which ignores the request.
        bool averaging = false;
    };

    explicit FakeDaqBoard(Behaviour b);
    FakeDaqBoard() : FakeDaqBoard(Behaviour{}) {}
    ~FakeDaqBoard();

    const std::string& path() const { return slavePath_; }
    void setAdc(std::uint16_t a0, std::uint16_t a1, std::uint16_t a2);
    void setSilent(bool s) { silent_ = s; } // stops sending anything (a hung board)
    void die();                             // closes the pty like an unplugged board
    void sendRaw(const std::string& bytes);  // queued for the board thread
    void reboot();                          // sends a new banner (reset while in use)

    std::vector<proto::HostCommand> commands() const;
    int count(char cmd) const;
    std::uint16_t duty() const { return duty_; }
    bool streaming() const { return streaming_; }
    int samplesSent() const { return samplesSent_; }

private:
    void run();
    void emitMsg(const proto::DeviceMessage& m);
    void handle(const proto::HostCommand& c, std::uint16_t seq);

    Behaviour b_;
    int master_ = -1, slave_ = -1;
    std::string slavePath_;
    std::thread thread_;
    std::atomic<bool> stop_{false}, silent_{false}, dead_{false}, streaming_{false}, reboot_{false};
    std::atomic<std::uint16_t> duty_{0};
    std::atomic<int> samplesSent_{0};
    std::atomic<std::uint32_t> adc_{0};
    std::atomic<int> rateHz_{100};
    std::atomic<bool> averaged_{false};
    std::uint16_t seq_ = 0;
    std::uint32_t tick_ms_ = 0;
    mutable std::mutex mu_;
    std::vector<proto::HostCommand> commands_;
    std::string outbox_;
};

} // namespace sma::dev::test
