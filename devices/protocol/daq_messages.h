#pragma once
// The typed messages of the DAQ protocol (PROTOCOL.md tables) on top of Frame.
// decode: device frames → messages on the host; encode: both directions (the
// host sends commands; the fake devices of the tests send device messages).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "devices/protocol/frame.h"

namespace sma::dev::proto {

inline constexpr std::uint32_t kProtocolVersion = 1;
inline constexpr const char* kDeviceName = "SMADAQ";
inline constexpr int kAdcChannels = 3; // A0 = V_T/2, A1 = V_SMA/2, A2 = laser V_out
// Handshake feature bits (H,<features> -> I with a 9th field, the features granted).
inline constexpr std::uint32_t kFeatureAveraged = 0x1; // P frames: means of n conversions in tenths of a count
inline constexpr std::uint32_t kFeatureEkfExplicit = 0x2; // E frames: the on-board 2-state explicit EKF (3.6.1.2)
inline constexpr std::uint32_t kFeatureEkfAug = 0x4;      // E frames: the on-board 4-state augmented EKF (6.5)

namespace cmd {
inline constexpr char Hello = 'H', Rate = 'R', Go = 'G', Stop = 'X', Output = 'O', Limit = 'L',
                      Heartbeat = 'K', Query = 'Q';
}
// NAK codes
enum class NakCode : std::uint32_t { UnknownCommand = 1, BadArgument = 2, OutOfRange = 3, NotAllowed = 4 };

struct BannerMsg {
    std::string name;
    std::uint32_t proto = 0;
    std::string firmware;
};
struct IdentityMsg {
    std::uint16_t hostSeq = 0;
    std::string name;
    std::uint32_t proto = 0;
    std::string firmware;
    std::uint32_t adcBits = 0, pwmTop = 0, hardMaxDuty = 0, rateHz = 0;
    // The features granted, present only in the reply to an H that asked for some (firmware
    // 1.0 and a bare H: absent, the 8-field frame of protocol 1.0).
    std::optional<std::uint32_t> features;
};
struct SampleMsg {
    std::uint32_t t_ms = 0;                         // device tick time, wraps at 2^32 ms
    std::array<std::uint16_t, kAdcChannels> adc{};  // raw counts
    std::uint16_t duty = 0;                         // PWM compare value applied at that tick
};
// P (averaged, kFeatureAveraged): each channel the mean of n conversions, in tenths of a count.
struct AveragedSampleMsg {
    std::uint32_t t_ms = 0;
    std::array<std::uint16_t, kAdcChannels> tenths{}; // mean counts x 10, rounded half up
    std::uint16_t duty = 0;
    std::uint16_t n = 1;                               // conversions per channel
};
// E (kFeatureEkfExplicit / kFeatureEkfAug): the on-board estimate after the sample of t_ms, the
// floats as their IEEE-754 single-precision bit patterns (PROTOCOL.md, "On-board estimate").
struct OnboardEstimateMsg {
    std::uint32_t t_ms = 0;
    float T_C = 0, sigma_MPa = 0, delta_mm = 0, P_T = 0, P_sigma = 0;
    std::uint8_t zone = 0;        // 0 passive, 1 reverse, 2 forward
    bool diverged = false;        // the estimate holds its last good value
    bool unmeasured = false;      // no R this sample (too little current): prediction only
    std::uint16_t step_us = 0;    // the step's time on the board
    bool augmented = false;       // alpha1, alpha2 present (the 4-state form)
    float alpha1 = 0, alpha2 = 0;
};
struct AckMsg {
    std::uint16_t hostSeq = 0;
    char cmd = 0;
    std::uint32_t value = 0;
    bool clamped = false;
};
struct NakMsg {
    std::uint16_t hostSeq = 0;
    char cmd = 0;
    std::uint32_t code = 0;
};
struct FaultMsg {
    std::string code; // "WDT", "RST"
    std::uint32_t value = 0;
};
struct StatusMsg {
    std::uint32_t crcErrors = 0, malformed = 0, overflows = 0, wdtTrips = 0, txDrops = 0, rxFrames = 0;
};

// M (firmware 1.2, PROTOCOL.md "Standalone mode"): the board's own program started (RUN, waveform,
// end_ms) or ended (END, reason, t_ms since its start).
struct StandaloneMsg {
    bool end = false;
    std::string text;     // RUN: the waveform's name; END: the reason (TIME, TEMP, EST, HOST)
    std::uint32_t ms = 0; // RUN: when the program ends; END: how long it ran
};

using DeviceMessage =
    std::variant<BannerMsg, IdentityMsg, SampleMsg, AckMsg, NakMsg, FaultMsg, StatusMsg, AveragedSampleMsg,
                 OnboardEstimateMsg, StandaloneMsg>;

// nullopt for an unknown type or fields that do not match the table.
std::optional<DeviceMessage> decodeDeviceMessage(const Frame& f);
std::string encodeDeviceMessage(std::uint16_t seq, const DeviceMessage& m);

struct HostCommand {
    char cmd = 0;
    std::optional<std::uint32_t> arg;
};
std::optional<HostCommand> decodeHostCommand(const Frame& f);
std::string encodeHostCommand(std::uint16_t seq, const HostCommand& c);

} // namespace sma::dev::proto
