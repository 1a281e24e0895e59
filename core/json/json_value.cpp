// The JSON document model of json_value.h: value accessors with copy-on-write,
// an RFC 8259 parser with line/column errors, and a locale-independent writer.
#include "json/json_value.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unordered_set>

namespace sma::json {

namespace {

const char* typeName(Type t) {
    switch (t) {
    case Type::Null: return "null";
    case Type::Bool: return "bool";
    case Type::Number: return "number";
    case Type::String: return "string";
    case Type::Array: return "array";
    case Type::Object: return "object";
    }
    return "?";
}

[[noreturn]] void typeError(const char* wanted, Type got) {
    throw TypeError(std::string("JSON value is ") + typeName(got) + ", expected " + wanted);
}

} // namespace

// ---------------------------------------------------------------- Value

Value::Value(bool b) : type_(Type::Bool), b_(b) {}
Value::Value(double d) : type_(Type::Number), d_(d) {}
Value::Value(int i) : type_(Type::Number), d_(static_cast<double>(i)) {}
Value::Value(long long i) : type_(Type::Number), d_(static_cast<double>(i)) {}
Value::Value(const char* s) : type_(Type::String), s_(s ? s : "") {}
Value::Value(std::string s) : type_(Type::String), s_(std::move(s)) {}
Value::Value(std::string_view s) : type_(Type::String), s_(s) {}
Value::Value(Array a) : type_(Type::Array), a_(std::make_shared<Array>(std::move(a))) {}
Value::Value(Object o) : type_(Type::Object), o_(std::make_shared<Object>(std::move(o))) {}

bool Value::asBool() const {
    if (type_ != Type::Bool) typeError("bool", type_);
    return b_;
}
double Value::asNumber() const {
    if (type_ != Type::Number) typeError("number", type_);
    return d_;
}
const std::string& Value::asString() const {
    if (type_ != Type::String) typeError("string", type_);
    return s_;
}
const Array& Value::asArray() const {
    if (type_ != Type::Array) typeError("array", type_);
    return *a_;
}
Array& Value::asArray() {
    if (type_ != Type::Array) typeError("array", type_);
    detach();
    return *a_;
}
const Object& Value::asObject() const {
    if (type_ != Type::Object) typeError("object", type_);
    return *o_;
}
Object& Value::asObject() {
    if (type_ != Type::Object) typeError("object", type_);
    detach();
    return *o_;
}

// Copies share their array/object storage until one of them is mutated; the
// mutating accessors call this first so the other copies never see the change.
void Value::detach() {
    if (a_ && a_.use_count() > 1) a_ = std::make_shared<Array>(*a_);
    if (o_ && o_.use_count() > 1) o_ = std::make_shared<Object>(*o_);
}

const Value* Value::find(std::string_view key) const {
    if (type_ != Type::Object) return nullptr;
    for (const auto& m : *o_)
        if (m.first == key) return &m.second;
    return nullptr;
}

Value* Value::find(std::string_view key) {
    if (type_ != Type::Object) return nullptr;
    detach();
    for (auto& m : *o_)
        if (m.first == key) return &m.second;
    return nullptr;
}

Value& Value::set(std::string_view key, Value v) {
    if (type_ == Type::Null) *this = Value(Object{});
    if (type_ != Type::Object) typeError("object", type_);
    detach();
    for (auto& m : *o_)
        if (m.first == key) {
            m.second = std::move(v);
            return m.second;
        }
    o_->emplace_back(std::string(key), std::move(v));
    return o_->back().second;
}

Value& Value::operator[](std::string_view key) {
    if (type_ == Type::Null) *this = Value(Object{});
    if (type_ != Type::Object) typeError("object", type_);
    if (Value* v = find(key)) return *v;
    o_->emplace_back(std::string(key), Value());
    return o_->back().second;
}

void Value::push_back(Value v) {
    if (type_ == Type::Null) *this = Value(Array{});
    if (type_ != Type::Array) typeError("array", type_);
    detach();
    a_->push_back(std::move(v));
}

std::size_t Value::size() const {
    if (type_ == Type::Array) return a_->size();
    if (type_ == Type::Object) return o_->size();
    return 0;
}

// Objects compare as key sets (member order is kept for diffable files, but it
// carries no meaning); arrays compare element-wise; numbers with ==.
bool Value::operator==(const Value& other) const {
    if (type_ != other.type_) return false;
    switch (type_) {
    case Type::Null: return true;
    case Type::Bool: return b_ == other.b_;
    case Type::Number: return d_ == other.d_;
    case Type::String: return s_ == other.s_;
    case Type::Array: return a_ == other.a_ || *a_ == *other.a_;
    case Type::Object: {
        if (o_ == other.o_) return true;
        if (o_->size() != other.o_->size()) return false;
        for (const auto& m : *o_) {
            const Value* v = other.find(m.first);
            if (!v || *v != m.second) return false;
        }
        return true;
    }
    }
    return false;
}

// ---------------------------------------------------------------- parser

namespace {

constexpr int kMaxDepth = 256;

class Parser {
public:
    explicit Parser(std::string_view text) : s_(text) {}

    Value parseDocument() {
        // RFC 8259 8.1: a parser may ignore a leading byte order mark; editors on
        // Windows write one.
        if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
        skipWs();
        if (atEnd()) fail("empty document (expected a JSON value)");
        Value v = parseValue(0);
        skipWs();
        if (!atEnd()) fail("unexpected " + describe(pos_) + " after the JSON value");
        return v;
    }

private:
    std::string_view s_;
    std::size_t pos_ = 0;

    bool atEnd() const { return pos_ >= s_.size(); }
    char peek() const { return s_[pos_]; }

    // Line and column (1-based; columns count UTF-8 characters, so they match
    // what an editor shows) of byte offset `at`.
    [[noreturn]] void failAt(std::size_t at, const std::string& msg) const {
        int line = 1, col = 1;
        for (std::size_t i = 0; i < at && i < s_.size(); ++i) {
            unsigned char c = static_cast<unsigned char>(s_[i]);
            if (c == '\n') {
                ++line;
                col = 1;
            } else if ((c & 0xC0) != 0x80) {
                ++col;
            }
        }
        throw ParseError(std::to_string(line) + ":" + std::to_string(col) + ": " + msg, line, col);
    }
    [[noreturn]] void fail(const std::string& msg) const { failAt(pos_, msg); }

    std::string describe(std::size_t at) const {
        if (at >= s_.size()) return "end of input";
        unsigned char c = static_cast<unsigned char>(s_[at]);
        if (c >= 0x20 && c < 0x7F) return std::string("character '") + static_cast<char>(c) + "'";
        char buf[16];
        std::snprintf(buf, sizeof buf, "byte 0x%02X", c);
        return buf;
    }

    void skipWs() {
        while (!atEnd()) {
            char c = peek();
            if (c == ' ' || c == '\t' || c == '\n' || c == '\r')
                ++pos_;
            else
                break;
        }
    }

    Value parseValue(int depth) {
        if (atEnd()) fail("unexpected end of input (expected a JSON value)");
        char c = peek();
        switch (c) {
        case '{': return parseObject(depth + 1);
        case '[': return parseArray(depth + 1);
        case '"': return Value(parseString());
        case 't': return parseLiteral("true", Value(true));
        case 'f': return parseLiteral("false", Value(false));
        case 'n': return parseLiteral("null", Value());
        default:
            if (c == '-' || (c >= '0' && c <= '9')) return Value(parseNumber());
            fail("unexpected " + describe(pos_) + " (expected a JSON value)");
        }
    }

    Value parseLiteral(std::string_view word, Value v) {
        if (s_.substr(pos_, word.size()) != word) {
            std::size_t end = pos_;
            while (end < s_.size() && std::isalnum(static_cast<unsigned char>(s_[end])) && end - pos_ < 20)
                ++end;
            fail("invalid literal '" + std::string(s_.substr(pos_, end - pos_)) + "' (expected " +
                 std::string(word) + ")");
        }
        pos_ += word.size();
        return v;
    }

    void checkDepth(int depth) const {
        if (depth > kMaxDepth)
            fail("nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    }

    Value parseArray(int depth) {
        checkDepth(depth);
        ++pos_; // '['
        Array arr;
        skipWs();
        if (!atEnd() && peek() == ']') {
            ++pos_;
            return Value(std::move(arr));
        }
        for (;;) {
            skipWs();
            arr.push_back(parseValue(depth));
            skipWs();
            if (atEnd()) fail("unexpected end of input (expected ',' or ']' after array element)");
            char c = peek();
            if (c == ',') {
                ++pos_;
                skipWs();
                if (!atEnd() && peek() == ']') fail("trailing ',' before ']' (expected an array element)");
                continue;
            }
            if (c == ']') {
                ++pos_;
                return Value(std::move(arr));
            }
            fail("expected ',' or ']' after array element, got " + describe(pos_));
        }
    }

    Value parseObject(int depth) {
        checkDepth(depth);
        ++pos_; // '{'
        Object obj;
        skipWs();
        if (!atEnd() && peek() == '}') {
            ++pos_;
            return Value(std::move(obj));
        }
        std::unordered_set<std::string> seen; // the keys so far, once there are many
        for (;;) {
            skipWs();
            if (atEnd()) fail("unexpected end of input (expected a string key)");
            if (peek() != '"') {
                if (peek() == '}') fail("trailing ',' before '}' (expected a string key)");
                fail("expected a string key, got " + describe(pos_));
            }
            std::size_t keyPos = pos_;
            std::string key = parseString();
            // A linear scan for small objects, a set beyond (a 16 MB object of a million keys
            // would otherwise take minutes to check).
            bool repeated = false;
            if (obj.size() < 32) {
                for (const auto& m : obj) repeated = repeated || m.first == key;
            } else {
                if (seen.empty())
                    for (const auto& m : obj) seen.insert(m.first);
                repeated = !seen.insert(key).second;
            }
            if (repeated) failAt(keyPos, "duplicate key '" + excerpt(key) + "'");
            skipWs();
            if (atEnd() || peek() != ':')
                fail("expected ':' after object key '" + excerpt(key) + "', got " + describe(pos_));
            ++pos_;
            skipWs();
            Value v = parseValue(depth);
            obj.emplace_back(std::move(key), std::move(v));
            skipWs();
            if (atEnd()) fail("unexpected end of input (expected ',' or '}' after object member)");
            char c = peek();
            if (c == ',') {
                ++pos_;
                continue;
            }
            if (c == '}') {
                ++pos_;
                return Value(std::move(obj));
            }
            fail("expected ',' or '}' after object member, got " + describe(pos_));
        }
    }

    static void appendUtf8(std::string& out, unsigned cp) {
        if (cp < 0x80) {
            out += static_cast<char>(cp);
        } else if (cp < 0x800) {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        } else {
            out += static_cast<char>(0xF0 | (cp >> 18));
            out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        }
    }

    unsigned parseHex4() {
        // pos_ is at the first hex digit.
        unsigned v = 0;
        for (int i = 0; i < 4; ++i) {
            if (pos_ + i >= s_.size()) failAt(pos_ + i, "incomplete \\u escape (expected 4 hex digits)");
            char c = s_[pos_ + i];
            unsigned d;
            if (c >= '0' && c <= '9')
                d = c - '0';
            else if (c >= 'a' && c <= 'f')
                d = c - 'a' + 10;
            else if (c >= 'A' && c <= 'F')
                d = c - 'A' + 10;
            else
                failAt(pos_ + i, "invalid \\u escape: " + describe(pos_ + i) + " is not a hex digit");
            v = v * 16 + d;
        }
        pos_ += 4;
        return v;
    }

    // Length of the valid UTF-8 sequence at `at` (RFC 3629: no overlongs, no
    // surrogates, nothing above U+10FFFF), or 0 if it is invalid.
    std::size_t utf8Length(std::size_t at) const {
        auto byte = [&](std::size_t i) -> unsigned {
            return i < s_.size() ? static_cast<unsigned char>(s_[i]) : 0u;
        };
        unsigned c = byte(at);
        auto cont = [&](std::size_t i) { return (byte(i) & 0xC0) == 0x80; };
        if (c < 0x80) return 1;
        if (c >= 0xC2 && c <= 0xDF) return cont(at + 1) ? 2 : 0;
        if (c >= 0xE0 && c <= 0xEF) {
            unsigned c1 = byte(at + 1);
            if (c == 0xE0 && c1 < 0xA0) return 0; // overlong
            if (c == 0xED && c1 >= 0xA0) return 0; // UTF-16 surrogate
            return cont(at + 1) && cont(at + 2) ? 3 : 0;
        }
        if (c >= 0xF0 && c <= 0xF4) {
            unsigned c1 = byte(at + 1);
            if (c == 0xF0 && c1 < 0x90) return 0; // overlong
            if (c == 0xF4 && c1 >= 0x90) return 0; // above U+10FFFF
            return cont(at + 1) && cont(at + 2) && cont(at + 3) ? 4 : 0;
        }
        return 0;
    }

    std::string parseString() {
        std::size_t start = pos_;
        ++pos_; // opening quote
        std::string out;
        for (;;) {
            if (atEnd()) failAt(start, "unterminated string");
            unsigned char c = static_cast<unsigned char>(peek());
            if (c == '"') {
                ++pos_;
                return out;
            }
            if (c < 0x20) {
                char buf[64];
                std::snprintf(buf, sizeof buf, "control character U+%04X in string (escape it)", c);
                fail(buf);
            }
            if (c == '\\') {
                std::size_t escPos = pos_;
                ++pos_;
                if (atEnd()) failAt(start, "unterminated string");
                char e = peek();
                ++pos_;
                switch (e) {
                case '"': out += '"'; break;
                case '\\': out += '\\'; break;
                case '/': out += '/'; break;
                case 'b': out += '\b'; break;
                case 'f': out += '\f'; break;
                case 'n': out += '\n'; break;
                case 'r': out += '\r'; break;
                case 't': out += '\t'; break;
                case 'u': {
                    unsigned cp = parseHex4();
                    if (cp >= 0xD800 && cp <= 0xDBFF) {
                        // A high surrogate must be followed by an escaped low one.
                        if (s_.substr(pos_, 2) != "\\u")
                            failAt(escPos, "unpaired UTF-16 surrogate in \\u escape");
                        pos_ += 2;
                        unsigned lo = parseHex4();
                        if (lo < 0xDC00 || lo > 0xDFFF)
                            failAt(escPos, "unpaired UTF-16 surrogate in \\u escape");
                        cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                    } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
                        failAt(escPos, "unpaired UTF-16 surrogate in \\u escape");
                    }
                    appendUtf8(out, cp);
                    break;
                }
                default:
                    failAt(escPos, "invalid escape '\\" + (e >= 0x20 && e < 0x7F ? std::string(1, e) : "?") +
                                       "' in string");
                }
                continue;
            }
            std::size_t n = utf8Length(pos_);
            if (n == 0) fail("invalid UTF-8 " + describe(pos_) + " in string");
            out.append(s_.substr(pos_, n));
            pos_ += n;
        }
    }

    // RFC 8259 6: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
    double parseNumber() {
        std::size_t start = pos_;
        auto digits = [&] {
            std::size_t n = 0;
            while (!atEnd() && peek() >= '0' && peek() <= '9') {
                ++pos_;
                ++n;
            }
            return n;
        };
        if (peek() == '-') ++pos_;
        if (atEnd() || !(peek() >= '0' && peek() <= '9'))
            fail("invalid number: expected a digit after '-', got " + describe(pos_));
        std::size_t intStart = pos_;
        if (peek() == '0') {
            ++pos_;
            if (!atEnd() && peek() >= '0' && peek() <= '9')
                failAt(intStart, "invalid number: leading zeros are not allowed");
        } else {
            digits();
        }
        bool intIsZero = s_[intStart] == '0';
        std::size_t intDigits = pos_ - intStart;
        std::size_t leadingFracZeros = 0;
        if (!atEnd() && peek() == '.') {
            ++pos_;
            std::size_t fracStart = pos_;
            if (digits() == 0) fail("invalid number: expected a digit after '.', got " + describe(pos_));
            while (fracStart + leadingFracZeros < pos_ && s_[fracStart + leadingFracZeros] == '0')
                ++leadingFracZeros;
        }
        long long exponent = 0;
        if (!atEnd() && (peek() == 'e' || peek() == 'E')) {
            ++pos_;
            bool neg = false;
            if (!atEnd() && (peek() == '+' || peek() == '-')) {
                neg = peek() == '-';
                ++pos_;
            }
            std::size_t expStart = pos_;
            if (digits() == 0)
                fail("invalid number: expected a digit in the exponent, got " + describe(pos_));
            for (std::size_t i = expStart; i < pos_ && exponent < 100000; ++i)
                exponent = exponent * 10 + (s_[i] - '0');
            if (neg) exponent = -exponent;
        }
        const char* first = s_.data() + start;
        const char* last = s_.data() + pos_;
        double d = 0.0;
        auto [ptr, ec] = std::from_chars(first, last, d);
        if (ec == std::errc::result_out_of_range) {
            // from_chars reports both overflow and underflow; underflow to zero is
            // harmless (RFC 8259 6 lets us approximate), overflow is an error.
            long long magnitude = exponent + (intIsZero ? -static_cast<long long>(leadingFracZeros) - 1
                                                        : static_cast<long long>(intDigits) - 1);
            if (magnitude < 0) return s_[start] == '-' ? -0.0 : 0.0;
            failAt(start, "number " + std::string(first, last) + " is out of range for a double");
        }
        if (ec != std::errc() || ptr != last) failAt(start, "invalid number '" + std::string(first, last) + "'");
        return d;
    }
};

// ---------------------------------------------------------------- writer

void writeNumber(std::string& out, double d) {
    if (!std::isfinite(d)) {
        out += "null"; // JSON has no NaN/Inf
        return;
    }
    char buf[32];
    // Shortest representation that reads back to the same double; never uses the
    // locale's decimal separator.
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, d);
    out.append(buf, ptr);
}

void writeString(std::string& out, std::string_view s) {
    out += '"';
    for (char ch : s) {
        unsigned char c = static_cast<unsigned char>(ch);
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\b': out += "\\b"; break;
        case '\f': out += "\\f"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
            if (c < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04X", c);
                out += buf;
            } else {
                out += ch;
            }
        }
    }
    out += '"';
}

bool isScalar(const Value& v) { return !v.isArray() && !v.isObject(); }

void writeValue(std::string& out, const Value& v, int indent, int level);

void newline(std::string& out, int indent, int level) {
    out += '\n';
    out.append(static_cast<std::size_t>(indent) * level, ' ');
}

void writeArray(std::string& out, const Array& a, int indent, int level) {
    if (a.empty()) {
        out += "[]";
        return;
    }
    bool pretty = indent >= 0;
    // Short arrays of scalars (a [t, V] point, a vector) stay on one line when
    // pretty-printing: a table of points reads far better that way.
    bool inlineArray = pretty && a.size() <= 16;
    for (const auto& e : a) inlineArray = inlineArray && isScalar(e);
    out += '[';
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (i) out += inlineArray ? ", " : ",";
        if (pretty && !inlineArray) newline(out, indent, level + 1);
        writeValue(out, a[i], indent, level + 1);
    }
    if (pretty && !inlineArray) newline(out, indent, level);
    out += ']';
}

void writeObject(std::string& out, const Object& o, int indent, int level) {
    if (o.empty()) {
        out += "{}";
        return;
    }
    bool pretty = indent >= 0;
    out += '{';
    for (std::size_t i = 0; i < o.size(); ++i) {
        if (i) out += ',';
        if (pretty) newline(out, indent, level + 1);
        writeString(out, o[i].first);
        out += pretty ? ": " : ":";
        writeValue(out, o[i].second, indent, level + 1);
    }
    if (pretty) newline(out, indent, level);
    out += '}';
}

void writeValue(std::string& out, const Value& v, int indent, int level) {
    switch (v.type()) {
    case Type::Null: out += "null"; break;
    case Type::Bool: out += v.asBool() ? "true" : "false"; break;
    case Type::Number: writeNumber(out, v.asNumber()); break;
    case Type::String: writeString(out, v.asString()); break;
    case Type::Array: writeArray(out, v.asArray(), indent, level); break;
    case Type::Object: writeObject(out, v.asObject(), indent, level); break;
    }
}

} // namespace

Value parse(std::string_view text) { return Parser(text).parseDocument(); }

std::string dump(const Value& v, int indent) {
    std::string out;
    writeValue(out, v, indent, 0);
    return out;
}

Value parseFile(const std::string& path, InputKind kind) {
    const std::string text = readInputFile(path, kind);
    try {
        return parse(text);
    } catch (const ParseError& e) {
        throw ParseError(path + ":" + e.what(), e.line, e.column);
    }
}

void writeFile(const std::string& path, const Value& v, int indent) {
    // Write a sibling temp file and rename it over the target, so a crash or a
    // full disk never leaves a half-written parameter file behind.
    const std::string tmp = path + ".tmp";
    const std::string text = dump(v, indent) + '\n';
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) {
            std::remove(tmp.c_str());
            throw std::runtime_error("cannot write '" + tmp + "'");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::string err = std::strerror(errno);
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + err);
    }
}

} // namespace sma::json
