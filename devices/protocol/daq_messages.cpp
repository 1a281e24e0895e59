#include "devices/protocol/daq_messages.h"

#include <bit>

namespace sma::dev::proto {
namespace {

template <class... F>
struct Overload : F... {
    using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

bool hexFields(const Frame& f, std::size_t first, std::size_t n, std::uint32_t* out) {
    for (std::size_t i = 0; i < n; ++i) {
        auto v = f.hex(first + i);
        if (!v) return false;
        out[i] = *v;
    }
    return true;
}

float floatOf(std::uint32_t bits) { return std::bit_cast<float>(bits); }
std::string hexOf(float v) { return toHex(std::bit_cast<std::uint32_t>(v), 8); }

std::optional<DeviceMessage> decodeEstimate(const Frame& f) {
    const std::size_t n = f.fieldCount();
    if (n != 8 && n != 10) return std::nullopt;
    std::uint32_t v[10];
    if (!hexFields(f, 0, n, v) || v[6] > 0xFF || v[7] > 0xFFFF || (v[6] & 0x0F) > 2) return std::nullopt;
    OnboardEstimateMsg e;
    e.t_ms = v[0];
    e.T_C = floatOf(v[1]);
    e.sigma_MPa = floatOf(v[2]);
    e.delta_mm = floatOf(v[3]);
    e.P_T = floatOf(v[4]);
    e.P_sigma = floatOf(v[5]);
    e.zone = std::uint8_t(v[6] & 0x0F);
    e.diverged = (v[6] & 0x10) != 0;
    e.unmeasured = (v[6] & 0x20) != 0;
    e.step_us = std::uint16_t(v[7]);
    e.augmented = n == 10;
    if (e.augmented) {
        e.alpha1 = floatOf(v[8]);
        e.alpha2 = floatOf(v[9]);
    }
    return e;
}

bool oneLetter(std::string_view s) { return s.size() == 1 && s[0] >= 'A' && s[0] <= 'Z'; }

} // namespace

std::optional<DeviceMessage> decodeDeviceMessage(const Frame& f) {
    const std::size_t n = f.fieldCount();
    switch (f.type()) {
    case 'B': {
        if (n != 3) return std::nullopt;
        auto proto = f.hex(1);
        if (!proto) return std::nullopt;
        return BannerMsg{std::string(f.field(0)), *proto, std::string(f.field(2))};
    }
    case 'I': {
        if (n != 8 && n != 9) return std::nullopt;
        std::uint32_t seq, proto, rest[5];
        if (!hexFields(f, 0, 1, &seq) || seq > 0xFFFF || !hexFields(f, 2, 1, &proto) ||
            !hexFields(f, 4, n - 4, rest))
            return std::nullopt;
        IdentityMsg id{std::uint16_t(seq), std::string(f.field(1)), proto, std::string(f.field(3)),
                       rest[0], rest[1], rest[2], rest[3], std::nullopt};
        if (n == 9) id.features = rest[4];
        return id;
    }
    case 'P': {
        if (n != 6) return std::nullopt;
        std::uint32_t v[6];
        if (!hexFields(f, 0, 6, v)) return std::nullopt;
        for (int i = 1; i < 6; ++i)
            if (v[i] > 0xFFFF) return std::nullopt;
        if (v[5] == 0) return std::nullopt; // a mean of no conversions
        return AveragedSampleMsg{v[0], {std::uint16_t(v[1]), std::uint16_t(v[2]), std::uint16_t(v[3])},
                                 std::uint16_t(v[4]), std::uint16_t(v[5])};
    }
    case 'E': return decodeEstimate(f);
    case 'S': {
        if (n != 5) return std::nullopt;
        std::uint32_t v[5];
        if (!hexFields(f, 0, 5, v)) return std::nullopt;
        for (int i = 1; i < 5; ++i)
            if (v[i] > 0xFFFF) return std::nullopt;
        return SampleMsg{v[0], {std::uint16_t(v[1]), std::uint16_t(v[2]), std::uint16_t(v[3])},
                         std::uint16_t(v[4])};
    }
    case 'A': {
        if (n != 3 && n != 4) return std::nullopt;
        std::uint32_t seq, value;
        if (!hexFields(f, 0, 1, &seq) || seq > 0xFFFF || !oneLetter(f.field(1)) || !hexFields(f, 2, 1, &value))
            return std::nullopt;
        if (n == 4 && f.field(3) != "C") return std::nullopt;
        return AckMsg{std::uint16_t(seq), f.field(1)[0], value, n == 4};
    }
    case 'N': {
        if (n != 3) return std::nullopt;
        std::uint32_t seq, code;
        if (!hexFields(f, 0, 1, &seq) || seq > 0xFFFF || !oneLetter(f.field(1)) || !hexFields(f, 2, 1, &code))
            return std::nullopt;
        return NakMsg{std::uint16_t(seq), f.field(1)[0], code};
    }
    case 'F': {
        if (n != 2 || f.field(0).empty()) return std::nullopt;
        auto v = f.hex(1);
        if (!v) return std::nullopt;
        return FaultMsg{std::string(f.field(0)), *v};
    }
    case 'M': {
        if (n != 3 || (f.field(0) != "RUN" && f.field(0) != "END") || f.field(1).empty()) return std::nullopt;
        auto v = f.hex(2);
        if (!v) return std::nullopt;
        return StandaloneMsg{f.field(0) == "END", std::string(f.field(1)), *v};
    }
    case 'T': {
        if (n != 6) return std::nullopt;
        std::uint32_t v[6];
        if (!hexFields(f, 0, 6, v)) return std::nullopt;
        return StatusMsg{v[0], v[1], v[2], v[3], v[4], v[5]};
    }
    default:
        return std::nullopt;
    }
}

std::string encodeDeviceMessage(std::uint16_t seq, const DeviceMessage& m) {
    return std::visit(
        Overload{
            [&](const BannerMsg& b) { return encodeFrame('B', seq, {b.name, toHex(b.proto), b.firmware}); },
            [&](const IdentityMsg& i) {
                if (i.features)
                    return encodeFrame('I', seq,
                                       {toHex(i.hostSeq), i.name, toHex(i.proto), i.firmware, toHex(i.adcBits),
                                        toHex(i.pwmTop), toHex(i.hardMaxDuty), toHex(i.rateHz), toHex(*i.features)});
                return encodeFrame('I', seq,
                                   {toHex(i.hostSeq), i.name, toHex(i.proto), i.firmware, toHex(i.adcBits),
                                    toHex(i.pwmTop), toHex(i.hardMaxDuty), toHex(i.rateHz)});
            },
            [&](const AveragedSampleMsg& s) {
                return encodeFrame('P', seq,
                                   {toHex(s.t_ms, 8), toHex(s.tenths[0], 4), toHex(s.tenths[1], 4),
                                    toHex(s.tenths[2], 4), toHex(s.duty, 3), toHex(s.n)});
            },
            [&](const OnboardEstimateMsg& e) {
                const std::uint32_t flags = e.zone | (e.diverged ? 0x10u : 0u) | (e.unmeasured ? 0x20u : 0u);
                if (e.augmented)
                    return encodeFrame('E', seq,
                                       {toHex(e.t_ms, 8), hexOf(e.T_C), hexOf(e.sigma_MPa), hexOf(e.delta_mm),
                                        hexOf(e.P_T), hexOf(e.P_sigma), toHex(flags, 2), toHex(e.step_us),
                                        hexOf(e.alpha1), hexOf(e.alpha2)});
                return encodeFrame('E', seq,
                                   {toHex(e.t_ms, 8), hexOf(e.T_C), hexOf(e.sigma_MPa), hexOf(e.delta_mm),
                                    hexOf(e.P_T), hexOf(e.P_sigma), toHex(flags, 2), toHex(e.step_us)});
            },
            [&](const SampleMsg& s) {
                return encodeFrame('S', seq,
                                   {toHex(s.t_ms, 8), toHex(s.adc[0], 3), toHex(s.adc[1], 3),
                                    toHex(s.adc[2], 3), toHex(s.duty, 3)});
            },
            [&](const AckMsg& a) {
                const std::string c(1, a.cmd);
                if (a.clamped) return encodeFrame('A', seq, {toHex(a.hostSeq), c, toHex(a.value), "C"});
                return encodeFrame('A', seq, {toHex(a.hostSeq), c, toHex(a.value)});
            },
            [&](const NakMsg& k) {
                return encodeFrame('N', seq, {toHex(k.hostSeq), std::string(1, k.cmd), toHex(k.code)});
            },
            [&](const FaultMsg& f) { return encodeFrame('F', seq, {f.code, toHex(f.value)}); },
            [&](const StandaloneMsg& a) {
                return encodeFrame('M', seq, {a.end ? "END" : "RUN", a.text, toHex(a.ms)});
            },
            [&](const StatusMsg& s) {
                return encodeFrame('T', seq,
                                   {toHex(s.crcErrors), toHex(s.malformed), toHex(s.overflows),
                                    toHex(s.wdtTrips), toHex(s.txDrops), toHex(s.rxFrames)});
            },
        },
        m);
}

std::optional<HostCommand> decodeHostCommand(const Frame& f) {
    switch (f.type()) {
    case cmd::Hello: { // bare (protocol 1.0) or with the features the host asks for
        if (f.fieldCount() == 0) return HostCommand{f.type(), std::nullopt};
        auto v = f.hex(0);
        if (f.fieldCount() != 1 || !v) return std::nullopt;
        return HostCommand{f.type(), *v};
    }
    case cmd::Go: case cmd::Stop: case cmd::Heartbeat: case cmd::Query:
        if (f.fieldCount() != 0) return std::nullopt;
        return HostCommand{f.type(), std::nullopt};
    case cmd::Rate: case cmd::Output: case cmd::Limit: {
        auto v = f.hex(0);
        if (f.fieldCount() != 1 || !v) return std::nullopt;
        return HostCommand{f.type(), *v};
    }
    default:
        return std::nullopt;
    }
}

std::string encodeHostCommand(std::uint16_t seq, const HostCommand& c) {
    if (c.arg) return encodeFrame(c.cmd, seq, {toHex(*c.arg)});
    return encodeFrame(c.cmd, seq, {});
}

} // namespace sma::dev::proto
