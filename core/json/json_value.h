#pragma once
// The JSON document model for parameter sets, waveforms and summaries: RFC 8259 values,
// objects keep their key order (files stay diffable after a load/save round trip), numbers
// are doubles written with round-trip precision and always with a '.' decimal point whatever
// the locale. nlohmann::json (Debian's nlohmann-json3-dev) does the parsing, inside
// json_value.cpp only; the Qt layers convert QJson to and from this model in memory.
#include <cstddef>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/input_file.h"

namespace sma::json {

class Value;
using Array = std::vector<Value>;
using Member = std::pair<std::string, Value>;
using Object = std::vector<Member>; // insertion order kept; keys unique

// GCC's -Wshadow takes the scoped enumerators Array and Object for shadows of the aliases above,
// although Type::Array can never hide sma::json::Array; the names are JSON's own, so they stay.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
enum class Type { Null, Bool, Number, String, Array, Object };
#pragma GCC diagnostic pop

// Thrown by parse(): 1-based line and column of the offending character.
struct ParseError : std::runtime_error {
    ParseError(const std::string& what, int atLine, int atColumn)
        : std::runtime_error(what), line(atLine), column(atColumn) {}
    int line;
    int column;
};

// Thrown by the typed accessors when a value has the wrong type.
struct TypeError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Value {
public:
    Value() = default;                 // null
    Value(std::nullptr_t) {}
    Value(bool b);
    Value(double d);
    Value(int i);
    Value(long long i);
    Value(const char* s);
    Value(std::string s);
    Value(std::string_view s);
    Value(Array a);
    Value(Object o);

    Type type() const { return type_; }
    bool isNull() const { return type_ == Type::Null; }
    bool isBool() const { return type_ == Type::Bool; }
    bool isNumber() const { return type_ == Type::Number; }
    bool isString() const { return type_ == Type::String; }
    bool isArray() const { return type_ == Type::Array; }
    bool isObject() const { return type_ == Type::Object; }

    bool asBool() const;            // throws TypeError
    double asNumber() const;        // throws TypeError
    const std::string& asString() const;
    const Array& asArray() const;
    Array& asArray();
    const Object& asObject() const;
    Object& asObject();

    // Object access. find() returns nullptr when absent (or not an object).
    const Value* find(std::string_view key) const;
    Value* find(std::string_view key);
    bool contains(std::string_view key) const { return find(key) != nullptr; }
    // Inserts (keeps order) or replaces; turns a null value into an object first.
    Value& set(std::string_view key, Value v);
    // Inserts a null member if missing (turns null into object), like std::map.
    Value& operator[](std::string_view key);
    // Array append (turns null into array first).
    void push_back(Value v);
    std::size_t size() const; // elements of an array / members of an object, else 0

    bool operator==(const Value& other) const;
    bool operator!=(const Value& other) const { return !(*this == other); }

private:
    Type type_ = Type::Null;
    bool b_ = false;
    double d_ = 0.0;
    std::string s_;
    std::shared_ptr<Array> a_;   // shared_ptr keeps Value copyable while Array/Object are incomplete
    std::shared_ptr<Object> o_;
    void detach();               // copy-on-write before mutation
};

// Parses one JSON text (trailing whitespace allowed, anything else is an error).
// Errors carry line/column; nesting deeper than 256 is rejected; never crashes on any input.
Value parse(std::string_view text);

// Serializes. indent < 0: compact one line; otherwise pretty with that many spaces.
// Non-finite numbers are written as null (JSON has no NaN).
std::string dump(const Value& v, int indent = 2);

// Reads (io/input_file.h: a regular file within kind's size limit) and parses a file; errors
// name the file: "<path>:<line>:<col>: <message>". Throws InputFileError (a std::runtime_error:
// not a readable file of that kind) or ParseError (what() includes the path).
Value parseFile(const std::string& path, InputKind kind);
// Writes dump(v) + '\n' to path atomically (write temp, rename). Throws std::runtime_error.
void writeFile(const std::string& path, const Value& v, int indent = 2);

} // namespace sma::json
