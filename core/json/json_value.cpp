// The JSON document model of json_value.h: value accessors with copy-on-write, parsing by
// nlohmann::json with our line/column errors, and a locale-independent writer.
#include "json/json_value.h"

#include "io/number_format.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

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
//
// nlohmann::json's SAX parser reads the text (RFC 8259, UTF-8 validated, no recursion); the
// handler below builds our Value directly, rejects duplicate keys and nesting deeper than
// kMaxDepth, and turns nlohmann's errors (a byte offset and a message) into ParseError with the
// 1-based line:column of the offending token and a message that says what was expected there.

namespace {

constexpr int kMaxDepth = 256;

// A char iterator that remembers the furthest byte the lexer has looked at, so the handler
// knows where a key or a bracket is (nlohmann's SAX events carry no position).
struct TrackingIterator {
    using iterator_category = std::forward_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;

    const char* p = nullptr;
    const char** seen = nullptr;

    reference operator*() const {
        *seen = p;
        return *p;
    }
    TrackingIterator& operator++() {
        ++p;
        return *this;
    }
    TrackingIterator operator++(int) {
        TrackingIterator old = *this;
        ++p;
        return old;
    }
    bool operator==(const TrackingIterator& o) const { return p == o.p; }
    bool operator!=(const TrackingIterator& o) const { return p != o.p; }
};

// Where an error was found in the text, and how to say it.
class Diagnosis {
public:
    explicit Diagnosis(std::string_view text) : s_(text) {}

    [[noreturn]] void failAt(std::size_t at, const std::string& msg) const {
        // Line and column (1-based; columns count UTF-8 characters, so they match what an
        // editor shows) of byte offset `at`.
        int line = 1, col = 1;
        for (std::size_t i = 0; i < at && i < s_.size(); ++i) {
            const auto c = static_cast<unsigned char>(s_[i]);
            if (c == '\n') {
                ++line;
                col = 1;
            } else if ((c & 0xC0) != 0x80) {
                ++col;
            }
        }
        throw ParseError(std::to_string(line) + ":" + std::to_string(col) + ": " + msg, line, col);
    }

    std::string describe(std::size_t at) const {
        if (at >= s_.size()) return "end of input";
        const auto c = static_cast<unsigned char>(s_[at]);
        if (c >= 0x20 && c < 0x7F) return std::string("character '") + static_cast<char>(c) + "'";
        char buf[16];
        std::snprintf(buf, sizeof buf, "byte 0x%02X", c);
        return buf;
    }

    // The opening quote of the string whose closing quote (or, unterminated, whose end) is at
    // `at`: the nearest quote before it that no backslash escapes.
    std::size_t stringStart(std::size_t at) const {
        std::size_t i = std::min(at, s_.size());
        while (i > 0) {
            --i;
            if (s_[i] != '"' || i == at) continue;
            std::size_t slashes = 0;
            while (slashes < i && s_[i - 1 - slashes] == '\\') ++slashes;
            if (slashes % 2 == 0) return i;
        }
        return 0;
    }

    // The first byte of the token whose last byte is at `at` (a number ends in a digit, a
    // literal in a letter, a string in its closing quote, anything else is one byte).
    std::size_t tokenStart(std::size_t at) const {
        if (at >= s_.size()) return s_.size();
        const char c = s_[at];
        if (c == '"') return stringStart(at);
        std::size_t i = at;
        if (isDigit(c)) {
            while (i > 0) {
                const char p = s_[i - 1];
                if (p == '0' && isDigit(s_[i]) && zeroStartsNumber(i - 1)) break; // "0" then "1"
                if (isDigit(p) || ((p == '.' || p == 'e' || p == 'E') && i > 1 && isDigit(s_[i - 2])) ||
                    ((p == '+' || p == '-') && i > 1 && (s_[i - 2] == 'e' || s_[i - 2] == 'E'))) {
                    --i;
                    continue;
                }
                if (p == '-') --i;
                break;
            }
        } else if (std::isalpha(static_cast<unsigned char>(c))) {
            while (i > 0 && std::isalpha(static_cast<unsigned char>(s_[i - 1]))) --i;
        }
        return i;
    }

    // Digits at `start` right after a 0 that began a number (nlohmann reads "01" as two
    // numbers, 0 and 1): the offset of that 0, else npos.
    std::size_t leadingZero(std::size_t start) const {
        if (start > 0 && start < s_.size() && isDigit(s_[start]) && s_[start - 1] == '0' && zeroStartsNumber(start - 1))
            return start - 1;
        return std::string_view::npos;
    }
    // Whether the 0 at `z` is the first digit of a number (not of a fraction or an exponent).
    bool zeroStartsNumber(std::size_t z) const {
        if (z == 0) return true;
        const char p = s_[z - 1];
        if (p == '-') return z < 2 || (s_[z - 2] != 'e' && s_[z - 2] != 'E');
        return !isDigit(p) && std::string_view(".eE+").find(p) == std::string_view::npos;
    }

    // Where a literal the lexer gave up on at `at` began: the t/f/n of a partly matching
    // "true"/"false"/"null" just before it, else `at` itself.
    std::size_t literalStart(std::size_t at) const {
        for (std::string_view word : {"true", "false", "null"})
            for (std::size_t k = word.size() - 1; k >= 1; --k)
                if (at >= k && s_.substr(at - k, k) == word.substr(0, k)) return at - k;
        return at;
    }

    // The lead byte of the malformed UTF-8 sequence the lexer stopped in at `at`.
    std::size_t utf8Start(std::size_t at) const {
        std::size_t k = at;
        while (k > 0 && at - k < 3 && isContinuation(k - 1)) --k;
        if (k > 0) {
            const std::size_t lead = k - 1;
            const auto b = static_cast<unsigned char>(s_[lead]);
            const std::size_t len = b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC0 ? 2 : 1;
            if (len > 1 && lead + len > at) return lead;
        }
        return at;
    }

    // The backslash of the \u escape holding the lone surrogate the lexer stopped after.
    std::size_t surrogateEscape(std::size_t at, bool high) const {
        const std::size_t from = at > 12 ? at - 12 : 0;
        std::size_t found = std::string_view::npos;
        for (std::size_t k = at + 1; k-- > from;) {
            if (k + 6 > s_.size() || s_.substr(k, 2) != "\\u") continue;
            unsigned cp = 0;
            auto [p, ec] = std::from_chars(s_.data() + k + 2, s_.data() + k + 6, cp, 16);
            if (ec != std::errc() || p != s_.data() + k + 6) continue;
            const bool isHigh = cp >= 0xD800 && cp <= 0xDBFF;
            const bool isLow = cp >= 0xDC00 && cp <= 0xDFFF;
            if (high && isHigh) found = k;         // keep looking back: the earliest in reach
            if (!high && isLow) return k;          // the nearest
        }
        return found == std::string_view::npos ? at : found;
    }

    // Translates one nlohmann error. `pos` is nlohmann's count of bytes read (one past the
    // byte it stopped at; at the end of input it counts one more).
    [[noreturn]] void translate(std::size_t pos, int id, const std::string& what,
                                const std::string& lastKey) const {
        const std::size_t at = std::min(pos > 0 ? pos - 1 : 0, s_.size());
        auto has = [&](const char* needle) { return what.find(needle) != std::string::npos; };

        if (id == 406) { // out_of_range.406: number overflow
            const std::size_t start = tokenStart(at);
            failAt(start, "number " + std::string(s_.substr(start, at + 1 - start)) +
                              " is out of range for a double");
        }
        if (has("invalid BOM")) failAt(0, "incomplete UTF-8 byte order mark at the start");

        const bool badString = has("invalid string:");
        const bool badNumber = has("invalid number;");
        const bool badLiteral = has("invalid literal");
        const bool afterValue = has("; expected end of input");
        const bool inValue = has("while parsing value -") && !afterValue;
        const bool inKey = has("while parsing object key -");
        // What the lexer could not read is itself the problem where a value (or a key, for a
        // string) may stand; elsewhere the problem is that a ',', ':' or bracket is missing.
        if (badString && (inValue || inKey)) stringError(at, what);
        if (badNumber && inValue) numberError(at, what);

        // nlohmann reads a NUL byte as the end of the input.
        const bool atEnd = has("unexpected end of input") && at >= s_.size();
        std::size_t start = at;
        if (atEnd) start = s_.size();
        else if (badString) start = stringStart(at);
        else if (badNumber) start = numberStart(at);
        else if (badLiteral) start = literalStart(at);
        else if (!has("unexpected end of input")) start = tokenStart(at);
        if (!atEnd && !badLiteral) {
            const std::size_t zero = leadingZero(start);
            if (zero != std::string_view::npos) failAt(zero, "invalid number: leading zeros are not allowed");
        }
        const std::string got = describe(start);

        if (afterValue) failAt(start, "unexpected " + got + " after the JSON value");
        if (inKey) {
            if (atEnd) failAt(start, "unexpected end of input (expected a string key)");
            if (s_[start] == '}') failAt(start, "trailing ',' before '}' (expected a string key)");
            failAt(start, "expected a string key, got " + got);
        }
        if (has("while parsing object separator"))
            failAt(start, "expected ':' after object key '" + excerpt(lastKey) + "', got " + got);
        if (has("while parsing object -")) {
            if (atEnd) failAt(start, "unexpected end of input (expected ',' or '}' after object member)");
            failAt(start, "expected ',' or '}' after object member, got " + got);
        }
        if (has("while parsing array -")) {
            if (atEnd) failAt(start, "unexpected end of input (expected ',' or ']' after array element)");
            failAt(start, "expected ',' or ']' after array element, got " + got);
        }
        // Parsing a value.
        if (atEnd) {
            const std::size_t bom = s_.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
            const bool blank = s_.find_first_not_of(" \t\r\n", bom) == std::string_view::npos;
            failAt(start, blank ? "empty document (expected a JSON value)"
                                : "unexpected end of input (expected a JSON value)");
        }
        if (s_[start] == ']' && previousNonSpace(start) == ',')
            failAt(start, "trailing ',' before ']' (expected an array element)");
        if (badLiteral && start < at) {
            std::size_t end = start;
            while (end < s_.size() && std::isalnum(static_cast<unsigned char>(s_[end])) && end - start < 20) ++end;
            const char* word = s_[start] == 't' ? "true" : s_[start] == 'f' ? "false" : "null";
            failAt(start, "invalid literal '" + std::string(s_.substr(start, end - start)) + "' (expected " + word + ")");
        }
        if (inValue) failAt(start, "unexpected " + got + " (expected a JSON value)");
        // Anything not foreseen above: nlohmann's own words, without its prefix.
        const std::size_t colon = what.find(": ");
        failAt(at, colon == std::string::npos ? what : what.substr(colon + 2));
    }

    // A string the lexer rejected at `at`, where a value or a key may stand.
    [[noreturn]] void stringError(std::size_t at, const std::string& what) const {
        auto has = [&](const char* needle) { return what.find(needle) != std::string::npos; };
        if (has("control character")) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "control character U+%04X in string (escape it)",
                          static_cast<unsigned char>(s_[at]));
            failAt(at, buf);
        }
        if (has("forbidden character after backslash") && at < s_.size()) {
            const char e = s_[at];
            failAt(at - 1, "invalid escape '\\" + (e >= 0x20 && e < 0x7F ? std::string(1, e) : std::string("?")) +
                               "' in string");
        }
        if (has("must be followed by 4 hex digits")) {
            if (at >= s_.size()) failAt(at, "incomplete \\u escape (expected 4 hex digits)");
            failAt(at, "invalid \\u escape: " + describe(at) + " is not a hex digit");
        }
        if (has("must be followed by U+DC00"))
            failAt(surrogateEscape(at, true), "unpaired UTF-16 surrogate in \\u escape");
        if (has("must follow U+D800")) failAt(surrogateEscape(at, false), "unpaired UTF-16 surrogate in \\u escape");
        if (has("ill-formed UTF-8")) {
            const std::size_t lead = utf8Start(at);
            if (lead < s_.size()) failAt(lead, "invalid UTF-8 " + describe(lead) + " in string");
        }
        failAt(stringStart(at), "unterminated string"); // "missing closing quote"
    }

    // A number the lexer rejected at `at`, where a value may stand.
    [[noreturn]] void numberError(std::size_t at, const std::string& what) const {
        if (what.find("after '-'") != std::string::npos)
            failAt(at, "invalid number: expected a digit after '-', got " + describe(at));
        if (what.find("after '.'") != std::string::npos)
            failAt(at, "invalid number: expected a digit after '.', got " + describe(at));
        failAt(at, "invalid number: expected a digit in the exponent, got " + describe(at));
    }

    // After a NUL byte that nlohmann took for the end of the input, at `at`.
    [[noreturn]] void trailingNul(std::size_t at) const {
        failAt(at, "unexpected " + describe(at) + " after the JSON value");
    }

private:
    std::string_view s_;

    static bool isDigit(char c) { return c >= '0' && c <= '9'; }
    // The start of the malformed number whose bad byte is at `at`: the longest run before it
    // that is how a JSON number begins ("0-" is the number 0 and then a "-").
    std::size_t numberStart(std::size_t at) const {
        at = std::min(at, s_.size());
        std::size_t i = at;
        while (i > 0 && (isDigit(s_[i - 1]) || std::string_view("+-.eE").find(s_[i - 1]) != std::string_view::npos))
            --i;
        for (; i < at; ++i)
            if (isNumberPrefix(s_.substr(i, at - i))) return i;
        return at;
    }
    static bool isNumberPrefix(std::string_view t) {
        std::size_t i = 0;
        const std::size_t n = t.size();
        auto digits = [&] {
            while (i < n && isDigit(t[i])) ++i;
        };
        if (i < n && t[i] == '-') ++i;
        if (i == n) return true;
        if (!isDigit(t[i])) return false;
        if (t[i] == '0') ++i;
        else digits();
        if (i < n && t[i] == '.') {
            ++i;
            digits();
        }
        if (i < n && (t[i] == 'e' || t[i] == 'E')) {
            ++i;
            if (i < n && (t[i] == '+' || t[i] == '-')) ++i;
            digits();
        }
        return i == n;
    }
    char previousNonSpace(std::size_t at) const {
        const std::size_t i = s_.find_last_not_of(" \t\r\n", at == 0 ? 0 : at - 1);
        return at == 0 || i == std::string_view::npos ? '\0' : s_[i];
    }
    bool isContinuation(std::size_t i) const {
        return i < s_.size() && (static_cast<unsigned char>(s_[i]) & 0xC0) == 0x80;
    }
};

// A set of 64-bit hashes: open addressing with linear probing in a power-of-two table at most
// half full (a node-based std::unordered_set spends most of a large object's parse on misses).
class HashSet {
public:
    bool empty() const { return count_ == 0; }
    // False when h was already in the set.
    bool insert(std::uint64_t h) {
        if (h == 0) h = 1; // 0 marks an empty slot
        if (2 * (count_ + 1) > slots_.size()) grow();
        const std::size_t mask = slots_.size() - 1;
        for (std::size_t i = h & mask;; i = (i + 1) & mask) {
            if (slots_[i] == h) return false;
            if (slots_[i] == 0) {
                slots_[i] = h;
                ++count_;
                return true;
            }
        }
    }

private:
    std::vector<std::uint64_t> slots_;
    std::size_t count_ = 0;

    void grow() {
        std::vector<std::uint64_t> old(std::max<std::size_t>(64, 2 * slots_.size()), 0);
        old.swap(slots_);
        count_ = 0;
        for (std::uint64_t h : old)
            if (h != 0) insert(h);
    }
};

// Builds a Value from nlohmann's SAX events.
class Builder final : public nlohmann::json_sax<nlohmann::ordered_json> {
public:
    Builder(std::string_view text, const char** seen) : text_(text), seen_(seen), diag_(text) {}

    Value take() { return std::move(root_); }

    bool null() override { return add(Value()); }
    bool boolean(bool b) override { return add(Value(b)); }
    // Only a number written with '-' arrives as a signed integer, so a 0 here was "-0".
    bool number_integer(number_integer_t i) override {
        return add(Value(i == 0 ? -0.0 : static_cast<double>(i)));
    }
    bool number_unsigned(number_unsigned_t u) override { return add(Value(static_cast<double>(u))); }
    bool number_float(number_float_t d, const string_t&) override { return add(Value(d)); }
    bool string(string_t& s) override { return add(Value(std::move(s))); }
    bool binary(binary_t&) override { return false; } // never produced by the JSON reader

    bool start_object(std::size_t) override { return open(Value(Object{})); }
    bool start_array(std::size_t) override { return open(Value(Array{})); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t& k) override {
        Frame& f = stack_.back();
        if (isRepeated(f, k)) diag_.failAt(diag_.stringStart(here()), "duplicate key '" + excerpt(k) + "'");
        f.key = std::move(k);
        return true;
    }

    bool parse_error(std::size_t pos, const std::string&, const nlohmann::detail::exception& ex) override {
        diag_.translate(pos, ex.id, ex.what(), stack_.empty() ? std::string() : stack_.back().key);
    }

private:
    struct Frame {
        Value value;
        std::string key;                     // of the member being read, in an object
        HashSet keyHashes; // of the members' keys, once the object has many
    };
    std::string_view text_;
    const char** seen_;
    Diagnosis diag_;
    std::vector<Frame> stack_;
    Value root_;

    std::size_t here() const { return static_cast<std::size_t>(*seen_ - text_.data()); }

    // Whether the object being read already has the key `k`: a linear scan for small objects,
    // a table of key hashes beyond (a 16 MB object of a million keys would otherwise take
    // minutes to check), comparing the keys themselves only when a hash repeats.
    static bool isRepeated(Frame& f, const std::string& k) {
        const Object& members = f.value.asObject();
        if (members.size() < 32) {
            for (const auto& m : members)
                if (m.first == k) return true;
            return false;
        }
        if (f.keyHashes.empty())
            for (const auto& m : members) f.keyHashes.insert(std::hash<std::string>{}(m.first));
        if (f.keyHashes.insert(std::hash<std::string>{}(k))) return false;
        for (const auto& m : members)
            if (m.first == k) return true;
        return false;
    }

    bool add(Value v) {
        if (stack_.empty()) {
            root_ = std::move(v);
        } else if (Frame& f = stack_.back(); f.value.isArray()) {
            f.value.asArray().push_back(std::move(v));
        } else {
            f.value.asObject().emplace_back(std::move(f.key), std::move(v));
        }
        return true;
    }
    bool open(Value container) {
        if (static_cast<int>(stack_.size()) >= kMaxDepth)
            diag_.failAt(here(), "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
        stack_.push_back(Frame{std::move(container), {}, {}});
        return true;
    }
    bool close() {
        Value done = std::move(stack_.back().value);
        stack_.pop_back();
        return add(std::move(done));
    }
};

} // namespace

Value parse(std::string_view text) {
    const char* seen = text.data();
    Builder builder(text, &seen);
    const TrackingIterator first{text.data(), &seen};
    const TrackingIterator last{text.data() + text.size(), &seen};
    nlohmann::ordered_json::sax_parse(first, last, &builder);
    // nlohmann stops at a NUL byte as if the text ended there; what follows is not JSON.
    if (seen < text.data() + text.size() && *seen == '\0')
        Diagnosis(text).trailingNul(static_cast<std::size_t>(seen - text.data()));
    return builder.take();
}

// ---------------------------------------------------------------- writer

namespace {


void writeNumber(std::string& out, double d) {
    if (!std::isfinite(d)) {
        out += "null"; // JSON has no NaN/Inf
        return;
    }
    char buf[32];
    out.append(buf, formatShortest(buf, buf + sizeof buf, d));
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
