#include "devices/protocol/frame.h"

#include "devices/protocol/crc8.h"

namespace sma::dev::proto {

bool isFieldChar(char c) {
    return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' ||
           c == '.' || c == '+' || c == '-';
}

std::optional<std::uint32_t> parseHex(std::string_view s) {
    if (s.empty() || s.size() > 8) return std::nullopt;
    std::uint32_t v = 0;
    for (char c : s) {
        int d;
        if (c >= '0' && c <= '9') d = c - '0';
        else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
        else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
        else return std::nullopt;
        v = (v << 4) | std::uint32_t(d);
    }
    return v;
}

std::string toHex(std::uint32_t v, int minDigits) {
    static constexpr char digits[] = "0123456789ABCDEF";
    char buf[8];
    int n = 0;
    do {
        buf[n++] = digits[v & 0xF];
        v >>= 4;
    } while (v != 0 && n < 8);
    while (n < minDigits && n < 8) buf[n++] = '0';
    std::string s;
    s.reserve(std::size_t(n));
    while (n > 0) s.push_back(buf[--n]);
    return s;
}

std::string_view Frame::field(std::size_t i) const {
    if (i >= count_) return {};
    return std::string_view(text_.data() + start_[i], len_[i]);
}

std::optional<std::uint32_t> Frame::hex(std::size_t i) const {
    if (i >= count_) return std::nullopt;
    return parseHex(field(i));
}

bool Frame::assign(char type, std::uint16_t seq, std::initializer_list<std::string_view> fields) {
    if (type < 'A' || type > 'Z' || fields.size() > kMaxFields) return false;
    std::size_t pos = 0;
    std::uint8_t n = 0;
    for (std::string_view f : fields) {
        if (f.size() > kMaxFieldChars || pos + f.size() > text_.size()) return false;
        for (char c : f)
            if (!isFieldChar(c)) return false;
        start_[n] = std::uint8_t(pos);
        len_[n] = std::uint8_t(f.size());
        for (char c : f) text_[pos++] = c;
        ++n;
    }
    type_ = type;
    seq_ = seq;
    count_ = n;
    return true;
}

bool Frame::parseBody(std::string_view body) {
    // TYPE ',' SEQ (',' FIELD)*
    if (body.size() < 3 || body[0] < 'A' || body[0] > 'Z' || body[1] != ',') return false;
    std::string_view rest = body.substr(2);
    std::size_t comma = rest.find(',');
    std::string_view seqText = rest.substr(0, comma);
    if (seqText.size() > 4) return false;
    auto seq = parseHex(seqText);
    if (!seq) return false;
    std::size_t pos = 0;
    std::uint8_t n = 0;
    while (comma != std::string_view::npos) {
        rest = rest.substr(comma + 1);
        comma = rest.find(',');
        std::string_view f = rest.substr(0, comma);
        if (n >= kMaxFields || f.size() > kMaxFieldChars || pos + f.size() > text_.size()) return false;
        for (char c : f)
            if (!isFieldChar(c)) return false;
        start_[n] = std::uint8_t(pos);
        len_[n] = std::uint8_t(f.size());
        for (char c : f) text_[pos++] = c;
        ++n;
    }
    type_ = body[0];
    seq_ = std::uint16_t(*seq);
    count_ = n;
    return true;
}

bool appendFrame(std::string& out, char type, std::uint16_t seq,
                 std::initializer_list<std::string_view> fields) {
    Frame check;
    if (!check.assign(type, seq, fields)) return false;
    std::string body;
    body.reserve(kMaxFrameBytes);
    body.push_back(type);
    body.push_back(',');
    body += toHex(seq, 4);
    for (std::string_view f : fields) {
        body.push_back(',');
        body.append(f);
    }
    if (body.size() + 5 > kMaxFrameBytes) return false; // '$' '*' CC '\n'
    out.push_back('$');
    out += body;
    out.push_back('*');
    out += toHex(crc8(body), 2);
    out.push_back('\n');
    return true;
}

std::string encodeFrame(char type, std::uint16_t seq, std::initializer_list<std::string_view> fields) {
    std::string out;
    appendFrame(out, type, seq, fields);
    return out;
}

} // namespace sma::dev::proto
