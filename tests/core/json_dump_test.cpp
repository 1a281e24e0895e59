// The writer and the file functions: formats, round trips, atomic writes.
#include "json/json_value.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

using namespace sma::json;
namespace fs = std::filesystem;

namespace {

fs::path scratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    fs::path dir = fs::temp_directory_path() /
                   ("sma_json_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

} // namespace

TEST(JsonDump, CompactHasNoWhitespace) {
    Value v = parse(R"({ "a" : [ 1 , 2 ] , "b" : { "c" : null } , "d" : "x y" })");
    EXPECT_EQ(dump(v, -1), R"({"a":[1,2],"b":{"c":null},"d":"x y"})");
}

TEST(JsonDump, PrettyIndentsAndKeepsShortScalarArraysOnOneLine) {
    Value v = parse(R"({"name": "w", "points": [[0, 0], [8, 7]], "empty": [], "obj": {}})");
    EXPECT_EQ(dump(v, 2), "{\n"
                          "  \"name\": \"w\",\n"
                          "  \"points\": [\n"
                          "    [0, 0],\n"
                          "    [8, 7]\n"
                          "  ],\n"
                          "  \"empty\": [],\n"
                          "  \"obj\": {}\n"
                          "}");
    EXPECT_EQ(dump(Value(Object{{"a", 1}}), 4), "{\n    \"a\": 1\n}");
}

TEST(JsonDump, NumbersUseShortestRoundTripForm) {
    EXPECT_EQ(dump(Value(0.1), -1), "0.1");
    EXPECT_EQ(dump(Value(7.0), -1), "7");
    EXPECT_EQ(dump(Value(-3.9), -1), "-3.9");
    EXPECT_EQ(dump(Value(1e21), -1), "1e+21");
    EXPECT_EQ(dump(Value(1.0 / 3.0), -1), "0.3333333333333333");
}

TEST(JsonDump, NonFiniteNumbersBecomeNull) {
    Value v(Array{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()});
    EXPECT_EQ(dump(v, -1), "[null,null,null]");
}

TEST(JsonDump, EscapesStrings) {
    EXPECT_EQ(dump(Value(std::string("q\" b\\ \n\r\t\b\f \x01 \x1f /\xC3\xA9")), -1),
              R"("q\" b\\ \n\r\t\b\f \u0001 \u001F /)"
              "\xC3\xA9\"");
    EXPECT_EQ(dump(Value(std::string(1, '\0')), -1), "\"\\u0000\"");
}

TEST(JsonDump, RandomDoublesRoundTripBitExactly) {
    std::mt19937_64 rng(42);
    for (int i = 0; i < 20000; ++i) {
        double d;
        const std::uint64_t bits = rng();
        std::memcpy(&d, &bits, sizeof d);
        if (!std::isfinite(d)) continue;
        const double back = parse(dump(Value(d), -1)).asNumber();
        ASSERT_EQ(std::memcmp(&back, &d, sizeof d), 0) << dump(Value(d), -1);
    }
}

TEST(JsonDump, DocumentsRoundTripThroughBothFormats) {
    const Value v = parse(R"({"s": "\u00e9\ud83d\ude00\"\\", "n": [0, -0.5, 1e-300, 123456789012345],
                              "nested": {"a": [[], [{}], [true, false, null]], "b": ""}})");
    EXPECT_EQ(parse(dump(v, -1)), v);
    EXPECT_EQ(parse(dump(v, 2)), v);
    EXPECT_EQ(parse(dump(v, 0)), v);
    EXPECT_EQ(dump(parse(dump(v, 2)), 2), dump(v, 2)); // stable text, key order kept
}

TEST(JsonFile, WriteThenParseRoundTrips) {
    const fs::path dir = scratchDir();
    const std::string path = (dir / "p.json").string();
    const Value v = parse(R"({"b": 2, "a": [1.5, "x"]})");
    writeFile(path, v);
    EXPECT_EQ(parseFile(path, sma::InputKind::ParameterSet), v);
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, dump(v, 2) + "\n");
    fs::remove_all(dir);
}

TEST(JsonFile, WriteReplacesAnExistingFile) {
    const fs::path dir = scratchDir();
    const std::string path = (dir / "p.json").string();
    writeFile(path, Value(Object{{"v", 1}}));
    writeFile(path, Value(Object{{"v", 2}}), -1);
    EXPECT_EQ(parseFile(path, sma::InputKind::ParameterSet).find("v")->asNumber(), 2.0);
    fs::remove_all(dir);
}

TEST(JsonFile, WriteToMissingFolderThrowsNamingThePath) {
    const fs::path dir = scratchDir();
    const std::string path = (dir / "no" / "such" / "p.json").string();
    try {
        writeFile(path, Value(1));
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

TEST(JsonFile, ParseErrorsNameTheFileLineAndColumn) {
    const fs::path dir = scratchDir();
    const std::string path = (dir / "bad.json").string();
    std::ofstream(path) << "{\n  \"a\": 1,\n  \"a\": 2\n}\n";
    try {
        parseFile(path, sma::InputKind::ParameterSet);
        FAIL();
    } catch (const ParseError& e) {
        EXPECT_EQ(std::string(e.what()), path + ":3:3: duplicate key 'a'");
        EXPECT_EQ(e.line, 3);
        EXPECT_EQ(e.column, 3);
    }
    fs::remove_all(dir);
}

TEST(JsonFile, MissingFileThrowsRuntimeErrorNamingIt) {
    try {
        parseFile("/nonexistent/dir/x.json", sma::InputKind::ParameterSet);
        FAIL();
    } catch (const ParseError&) {
        FAIL() << "a missing file is not a parse error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.json"), std::string::npos);
    }
}
