// The RFC 8259 parser: values, escapes, numbers, and every error with its position.
#include "json/json_value.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <locale>
#include <random>
#include <string>

using namespace sma::json;

namespace {

struct ErrorAt {
    std::string message;
    int line = 0;
    int column = 0;
};

ErrorAt parseError(std::string_view text) {
    try {
        parse(text);
    } catch (const ParseError& e) {
        return {e.what(), e.line, e.column};
    }
    ADD_FAILURE() << "no ParseError for: " << text;
    return {};
}

} // namespace

TEST(JsonParse, ParsesAllValueKinds) {
    Value v = parse(R"( {"n": null, "t": true, "f": false, "i": -12, "d": 2.5e-3, "s": "x",
                        "a": [1, [2], {}], "o": {"k": []}} )");
    EXPECT_TRUE(v.find("n")->isNull());
    EXPECT_TRUE(v.find("t")->asBool());
    EXPECT_FALSE(v.find("f")->asBool());
    EXPECT_EQ(v.find("i")->asNumber(), -12.0);
    EXPECT_EQ(v.find("d")->asNumber(), 2.5e-3);
    EXPECT_EQ(v.find("s")->asString(), "x");
    EXPECT_EQ(v.find("a")->size(), 3u);
    EXPECT_TRUE(v.find("o")->find("k")->isArray());
    EXPECT_EQ(parse("3").asNumber(), 3.0);
    EXPECT_EQ(parse(" \t\r\n\"top\" \n").asString(), "top");
}

TEST(JsonParse, KeepsObjectMemberOrder) {
    Value v = parse(R"({"b": 1, "a": 2, "c": 3})");
    EXPECT_EQ(v.asObject()[0].first, "b");
    EXPECT_EQ(v.asObject()[1].first, "a");
    EXPECT_EQ(v.asObject()[2].first, "c");
}

TEST(JsonParse, DecodesEveryEscape) {
    EXPECT_EQ(parse(R"("\" \\ \/ \b \f \n \r \t")").asString(), "\" \\ / \b \f \n \r \t");
    EXPECT_EQ(parse(R"("\u0041\u00e9\u20AC")").asString(), "A\xC3\xA9\xE2\x82\xAC");
    EXPECT_EQ(parse(R"("\u0000")").asString(), std::string(1, '\0'));
}

TEST(JsonParse, DecodesSurrogatePairsToUtf8) {
    EXPECT_EQ(parse(R"("\ud83d\ude00")").asString(), "\xF0\x9F\x98\x80"); // U+1F600
    EXPECT_EQ(parse(R"("\uDBFF\uDFFF")").asString(), "\xF4\x8F\xBF\xBF"); // U+10FFFF
}

TEST(JsonParse, PassesRawUtf8Through) {
    EXPECT_EQ(parse("\"\xCE\xB5 = 0.03 \xC2\xB0""C\"").asString(), "\xCE\xB5 = 0.03 \xC2\xB0""C");
}

TEST(JsonParse, ParsesNumbersExactly) {
    EXPECT_EQ(parse("0").asNumber(), 0.0);
    EXPECT_TRUE(std::signbit(parse("-0").asNumber()));
    EXPECT_EQ(parse("0.1").asNumber(), 0.1);
    EXPECT_EQ(parse("1E3").asNumber(), 1000.0);
    EXPECT_EQ(parse("1e+3").asNumber(), 1000.0);
    EXPECT_EQ(parse("-2.5E-2").asNumber(), -0.025);
    EXPECT_EQ(parse("1.7976931348623157e308").asNumber(), 1.7976931348623157e308);
    EXPECT_EQ(parse("5e-324").asNumber(), 5e-324);
    EXPECT_EQ(parse("1e-400").asNumber(), 0.0); // underflow rounds to zero
    EXPECT_EQ(parse("0.0000001e-400").asNumber(), 0.0);
}

TEST(JsonParse, SkipsLeadingByteOrderMark) {
    EXPECT_EQ(parse("\xEF\xBB\xBF{\"a\": 1}").find("a")->asNumber(), 1.0);
}

TEST(JsonParse, AcceptsNestingUpTo256Levels) {
    std::string s = std::string(256, '[') + std::string(256, ']');
    EXPECT_NO_THROW(parse(s));
}

TEST(JsonParse, RejectsDeepNestingWithoutOverflowingTheStack) {
    ErrorAt e = parseError(std::string(257, '[') + std::string(257, ']'));
    EXPECT_EQ(e.message, "1:257: nesting deeper than 256 levels");
    EXPECT_EQ(e.column, 257);
    // A million levels would overflow the stack of a naive recursive parser.
    std::string deep;
    for (int i = 0; i < 1000000; ++i) deep += i % 2 ? "[" : "{\"a\":";
    e = parseError(deep);
    EXPECT_NE(e.message.find("nesting deeper than 256 levels"), std::string::npos);
}

TEST(JsonParse, ErrorsCarryOneBasedLineAndColumn) {
    ErrorAt e = parseError("{\n  \"a\": 1\n  \"b\": 2\n}");
    EXPECT_EQ(e.line, 3);
    EXPECT_EQ(e.column, 3);
    EXPECT_EQ(e.message, "3:3: expected ',' or '}' after object member, got character '\"'");
}

TEST(JsonParse, ColumnsCountCharactersNotBytes) {
    ErrorAt e = parseError("[\"\xC3\xA9\xC3\xA9\", x]"); // ["éé", x]
    EXPECT_EQ(e.line, 1);
    EXPECT_EQ(e.column, 8);
}

// Each malformed input, the error message it must give, and where.
struct BadInput {
    const char* text;
    const char* message;
    int line;
    int column;
};

class JsonParseErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(JsonParseErrors, ReportMessageLineAndColumn) {
    const BadInput& b = GetParam();
    ErrorAt e = parseError(b.text);
    EXPECT_EQ(e.message, b.message) << "input: " << b.text;
    EXPECT_EQ(e.line, b.line) << "input: " << b.text;
    EXPECT_EQ(e.column, b.column) << "input: " << b.text;
}

INSTANTIATE_TEST_SUITE_P(
    AllErrorKinds, JsonParseErrors,
    ::testing::Values(
        BadInput{"", "1:1: empty document (expected a JSON value)", 1, 1},
        BadInput{"  \n ", "2:2: empty document (expected a JSON value)", 2, 2},
        BadInput{"[1,", "1:4: unexpected end of input (expected a JSON value)", 1, 4},
        BadInput{"[1 2]", "1:4: expected ',' or ']' after array element, got character '2'", 1, 4},
        BadInput{"[1", "1:3: unexpected end of input (expected ',' or ']' after array element)", 1, 3},
        BadInput{"[1,]", "1:4: trailing ',' before ']' (expected an array element)", 1, 4},
        BadInput{"{\"a\":1,}", "1:8: trailing ',' before '}' (expected a string key)", 1, 8},
        BadInput{"{\"a\" 1}", "1:6: expected ':' after object key 'a', got character '1'", 1, 6},
        BadInput{"{a:1}", "1:2: expected a string key, got character 'a'", 1, 2},
        BadInput{"{\"a\":1", "1:7: unexpected end of input (expected ',' or '}' after object member)", 1, 7},
        BadInput{"{\"a\":1 \"b\":2}", "1:8: expected ',' or '}' after object member, got character '\"'", 1, 8},
        BadInput{"{\"x\":1,\n\"x\":2}", "2:1: duplicate key 'x'", 2, 1},
        BadInput{"tru", "1:1: invalid literal 'tru' (expected true)", 1, 1},
        BadInput{"nul", "1:1: invalid literal 'nul' (expected null)", 1, 1},
        BadInput{"False", "1:1: unexpected character 'F' (expected a JSON value)", 1, 1},
        BadInput{"1 2", "1:3: unexpected character '2' after the JSON value", 1, 3},
        BadInput{"{} x", "1:4: unexpected character 'x' after the JSON value", 1, 4},
        BadInput{"01", "1:1: invalid number: leading zeros are not allowed", 1, 1},
        BadInput{"-", "1:2: invalid number: expected a digit after '-', got end of input", 1, 2},
        BadInput{"-a", "1:2: invalid number: expected a digit after '-', got character 'a'", 1, 2},
        BadInput{"1.", "1:3: invalid number: expected a digit after '.', got end of input", 1, 3},
        BadInput{"1.e5", "1:3: invalid number: expected a digit after '.', got character 'e'", 1, 3},
        BadInput{"1e", "1:3: invalid number: expected a digit in the exponent, got end of input", 1, 3},
        BadInput{"[.5]", "1:2: unexpected character '.' (expected a JSON value)", 1, 2},
        BadInput{"+1", "1:1: unexpected character '+' (expected a JSON value)", 1, 1},
        BadInput{"[1e400]", "1:2: number 1e400 is out of range for a double", 1, 2},
        BadInput{"NaN", "1:1: unexpected character 'N' (expected a JSON value)", 1, 1},
        BadInput{"\"abc", "1:1: unterminated string", 1, 1},
        BadInput{"[\"a\nb\"]", "1:4: control character U+000A in string (escape it)", 1, 4},
        BadInput{"\"\\x\"", "1:2: invalid escape '\\x' in string", 1, 2},
        BadInput{"\"\\u12\"", "1:6: invalid \\u escape: character '\"' is not a hex digit", 1, 6},
        BadInput{"\"\\u12", "1:6: incomplete \\u escape (expected 4 hex digits)", 1, 6},
        BadInput{"\"\\ud83d\"", "1:2: unpaired UTF-16 surrogate in \\u escape", 1, 2},
        BadInput{"\"\\ud83d\\u0041\"", "1:2: unpaired UTF-16 surrogate in \\u escape", 1, 2},
        BadInput{"\"\\ude00\"", "1:2: unpaired UTF-16 surrogate in \\u escape", 1, 2},
        BadInput{"\"\xFF\"", "1:2: invalid UTF-8 byte 0xFF in string", 1, 2},
        BadInput{"\"\xC0\xAF\"", "1:2: invalid UTF-8 byte 0xC0 in string", 1, 2},    // overlong '/'
        BadInput{"\"\xED\xA0\x80\"", "1:2: invalid UTF-8 byte 0xED in string", 1, 2}, // raw surrogate
        BadInput{"\x01", "1:1: unexpected byte 0x01 (expected a JSON value)", 1, 1}));

TEST(JsonParse, RandomGarbageNeverCrashes) {
    std::mt19937 rng(12345);
    const std::string alphabet = "{}[]\",:.-+eE0123456789tfnrulsa\\u \n\t\xC3\xA9\xFF";
    int parsed = 0;
    for (int i = 0; i < 20000; ++i) {
        std::string s;
        const int len = static_cast<int>(rng() % 40);
        for (int k = 0; k < len; ++k)
            s += i % 2 ? static_cast<char>(rng() % 256) : alphabet[rng() % alphabet.size()];
        try {
            Value v = parse(s);
            (void)dump(v);
            ++parsed;
        } catch (const ParseError& e) {
            EXPECT_GE(e.line, 1);
            EXPECT_GE(e.column, 1);
        }
    }
    EXPECT_GT(parsed, 0); // some random strings are valid JSON ("5", "[]", ...)
}

TEST(JsonParse, MutatedValidDocumentsNeverCrash) {
    const std::string doc = R"({"type": "pwl", "points": [[0, 0], [8, 7.5e0]], "s": "\u00e9\n", "b": [true, null]})";
    std::mt19937 rng(7);
    for (int i = 0; i < 20000; ++i) {
        std::string s = doc;
        const int edits = 1 + static_cast<int>(rng() % 3);
        for (int k = 0; k < edits; ++k) {
            const std::size_t at = rng() % s.size();
            switch (rng() % 3) {
            case 0: s[at] = static_cast<char>(rng() % 256); break;
            case 1: s.erase(at, 1); break;
            default: s.insert(at, 1, "{}[],:\"\\"[rng() % 8]);
            }
        }
        try {
            parse(s);
        } catch (const ParseError&) {
        }
    }
    SUCCEED();
}

namespace {
// A global C++ locale with ',' as decimal point: iostream-based number code
// would start writing "2,5" under it.
struct CommaDecimal : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
};
} // namespace

TEST(JsonParse, NumbersIgnoreTheLocale) {
    const std::string oldC = std::setlocale(LC_ALL, nullptr);
    const char* german = nullptr;
    for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "de_DE", "fr_FR.UTF-8"})
        if (std::setlocale(LC_ALL, name)) {
            german = name;
            break;
        }
    const std::locale oldCpp = std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));

    const double v = parse("[2.5]").asArray()[0].asNumber();
    const std::string text = dump(Value(Array{0.125, 1e-7}), -1);

    std::locale::global(oldCpp);
    std::setlocale(LC_ALL, oldC.c_str());
    EXPECT_EQ(v, 2.5);
    EXPECT_EQ(text, "[0.125,1e-07]");
    if (!german) GTEST_LOG_(INFO) << "no comma-decimal C locale installed; checked the C++ global locale only";
}
