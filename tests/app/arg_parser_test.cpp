// smasense-cli's option parsing (CLI11 behind cli/arg_parser.h): the forms it takes and the
// usage errors (exit 2) it gives, in the words the CLI has always used.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "cli/arg_parser.h"

using sma::cli::ArgParser;
using sma::cli::UsageError;

namespace {

ArgParser declared() {
    ArgParser ap("smasense-cli x", "Synopsis.");
    ap.option("out", "rec.csv", "recording to write");
    ap.option("speed", "N", "speed", "1");
    ap.option("wire-T-shift", "C", "shift", "0");
    ap.flag("quiet", "no progress lines");
    ap.positional("set", "the set");
    ap.positional("more", "another", false);
    return ap;
}

std::string usageError(const std::vector<std::string>& args) {
    ArgParser ap = declared();
    try {
        ap.parse(args);
    } catch (const UsageError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(ArgParser, TakesBothValueFormsFlagsAndPositionals) {
    ArgParser ap = declared();
    ASSERT_TRUE(ap.parse({"--out", "a.csv", "s1", "--quiet", "--speed=-2.5", "s2"}));
    EXPECT_EQ(ap.get("out"), "a.csv");
    EXPECT_EQ(ap.number("speed"), -2.5);
    EXPECT_TRUE(ap.isSet("quiet"));
    ASSERT_EQ(ap.positionalCount(), 2u);
    EXPECT_EQ(ap.positionalValue(0), "s1");
    EXPECT_EQ(ap.positionalValue(1), "s2");
}

TEST(ArgParser, DefaultsAndTheLastRepeatCount) {
    ArgParser ap = declared();
    ASSERT_TRUE(ap.parse({"s1", "--wire-T-shift", "3", "--wire-T-shift", "4"}));
    EXPECT_EQ(ap.number("wire-T-shift"), 4.0);
    EXPECT_EQ(ap.number("speed"), 1.0);
    EXPECT_FALSE(ap.has("out"));
    EXPECT_FALSE(ap.maybe("out"));
    EXPECT_FALSE(ap.isSet("quiet"));
}

TEST(ArgParser, HelpStopsTheParse) {
    ArgParser ap = declared();
    EXPECT_FALSE(ap.parse({"s1", "--help"}));
    EXPECT_NE(ap.help().find("  --wire-T-shift <C>\n      shift (default: 0)\n"), std::string::npos);
}

TEST(ArgParser, UsageErrorsNameTheOption) {
    EXPECT_EQ(usageError({"s1", "--bogus"}), "smasense-cli x: unknown option --bogus (see smasense-cli x --help)");
    EXPECT_EQ(usageError({"s1", "--bogus=3"}), "smasense-cli x: unknown option --bogus (see smasense-cli x --help)");
    EXPECT_EQ(usageError({"s1", "--wire-t-shift", "3"}),
              "smasense-cli x: unknown option --wire-t-shift (see smasense-cli x --help)");
    EXPECT_EQ(usageError({"s1", "--out"}), "smasense-cli x: --out needs a value <rec.csv>");
    EXPECT_EQ(usageError({"s1", "--quiet=1"}), "smasense-cli x: --quiet takes no value");
    EXPECT_EQ(usageError({}), "smasense-cli x: missing argument <set> (see smasense-cli x --help)");
    EXPECT_EQ(usageError({"s1", "s2", "s3"}), "smasense-cli x: unexpected argument 's3'");
    ArgParser ap = declared();
    ASSERT_TRUE(ap.parse({"s1", "--speed", "abc"}));
    try {
        ap.number("speed");
        ADD_FAILURE() << "no UsageError";
    } catch (const UsageError& e) {
        EXPECT_STREQ(e.what(), "smasense-cli x: --speed expects a number, got 'abc'");
    }
}

TEST(ArgParser, ARepeatableOptionKeepsEveryValueInOrder) {
    ArgParser ap("smasense-cli x", "Synopsis.");
    ap.repeatable("in", "rec.csv", "recordings", true);
    ap.option("seed", "N", "seed", "1");
    ASSERT_TRUE(ap.parse({"--in", "a.csv", "--seed", "3", "--in=b.csv", "--in", "c.csv"}));
    EXPECT_EQ(ap.all("in"), (std::vector<std::string>{"a.csv", "b.csv", "c.csv"}));
    EXPECT_TRUE(ap.has("in"));
    // One value of a repeatable option reads as a plain one; several are never cut to the last.
    try {
        (void)ap.get("in");
        FAIL() << "get() of a repeated option must not pick one";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("--in is given 3 times"), std::string::npos) << e.what();
    }
    ArgParser one("smasense-cli x", "Synopsis.");
    one.repeatable("in", "rec.csv", "recordings");
    ASSERT_TRUE(one.parse({"--in", "a.csv"}));
    EXPECT_EQ(one.get("in"), "a.csv");
    ArgParser none("smasense-cli x", "Synopsis.");
    none.repeatable("in", "rec.csv", "recordings");
    ASSERT_TRUE(none.parse({}));
    EXPECT_TRUE(none.all("in").empty());
    EXPECT_FALSE(none.has("in"));
}

TEST(ArgParser, ARequiredOptionIsMarkedInHelpAndMissingItIsAUsageError) {
    ArgParser ap("smasense-cli x", "Synopsis.");
    ap.required("nominal-ohm", "R", "the resistor");
    ap.repeatable("in", "rec.csv", "recordings", true);
    ap.option("bins", "N", "bins", "20");
    const std::string help = ap.help();
    EXPECT_NE(help.find("--nominal-ohm <R>  (required)"), std::string::npos) << help;
    EXPECT_NE(help.find("--in <rec.csv>  (required)  (repeatable)"), std::string::npos) << help;
    EXPECT_EQ(help.find("--bins <N>  (required)"), std::string::npos) << help;
    try {
        ap.parse({"--in", "a.csv"});
        FAIL() << "a missing required option must be a usage error";
    } catch (const UsageError& e) {
        EXPECT_EQ(std::string(e.what()), "smasense-cli x: --nominal-ohm is required (see smasense-cli x --help)");
    }
    ArgParser ok("smasense-cli x", "Synopsis.");
    ok.required("nominal-ohm", "R", "the resistor");
    EXPECT_TRUE(ok.parse({"--nominal-ohm", "20"}));
    EXPECT_EQ(ok.number("nominal-ohm"), 20.0);
}
