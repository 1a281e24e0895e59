// The reader never crashes and throws nothing but RecordingError, whatever it is fed; what it does
// accept is self-consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "io/recording_reader.h"

namespace sma {
namespace {

const std::string kValid = "# format_version: 1\n"
                           "# app_version: 0.1.0\n"
                           "# start_time_utc: 2024-05-01T12:00:00.000Z\n"
                           "t_s,V_cmd_V,V_T_V,V_sma_V,R_meas_ohm,delta_meas_mm\n"
                           "0,0,0.1,0.05,33.5,0\n"
                           "# event: t=0.01 heater on\n"
                           "0.01,7,6.9,3.1,33.25,-1e-3\n"
                           "0.02,7,6.9,3.1,nan,\n"
                           "0.03,7,6.9,3.1,32.75,0.25\n";

// Accepted recordings must be rectangular with a non-decreasing time column.
void checkInvariants(const Recording& r, const std::string& input) {
    ASSERT_EQ(r.columns.size(), r.data.size()) << input;
    for (const auto& col : r.data) ASSERT_EQ(col.size(), r.rows()) << input;
    if (const auto* t = r.column("t_s")) {
        for (std::size_t i = 1; i < t->size(); ++i) ASSERT_LE((*t)[i - 1], (*t)[i]) << input;
    }
}

void feed(const std::string& input, int& accepted, int& rejected) {
    try {
        const Recording r = readRecordingFromString(input, "fuzz.csv");
        checkInvariants(r, input);
        ++accepted;
    } catch (const RecordingError& e) {
        ASSERT_EQ(e.file(), "fuzz.csv");
        ASSERT_NE(std::string(e.what()).find("fuzz.csv"), std::string::npos);
        ++rejected;
    }
}

TEST(RecordingFuzz, RandomBytesAndTokensNeverCrashTheReader) {
    std::mt19937 rng(12345);
    const std::vector<std::string> tokens = {
        "#", " ", ":", ",", "\n", "\r\n", "\r", "\"", "t_s", "a", "event", "t=", "1", "-", "+", ".", "e",
        "5", "nan", "inf", "1e999", "1e-400", "0x", "\xEF\xBB\xBF", std::string(1, '\0'), "\xff", "\t", "9"};
    int accepted = 0, rejected = 0;
    for (int i = 0; i < 4000; ++i) {
        std::string s;
        const int n = std::uniform_int_distribution<int>(0, 80)(rng);
        const bool bytes = i % 4 == 0;
        for (int k = 0; k < n; ++k) {
            if (bytes)
                s += static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
            else
                s += tokens[std::uniform_int_distribution<std::size_t>(0, tokens.size() - 1)(rng)];
        }
        feed(s, accepted, rejected);
        if (HasFatalFailure()) return;
    }
    EXPECT_GT(accepted, 0); // the generator does reach valid recordings too
    EXPECT_GT(rejected, 0);
}

TEST(RecordingFuzz, MutatedRecordingsNeverCrashTheReader) {
    std::mt19937 rng(777);
    int accepted = 0, rejected = 0;
    const char alphabet[] = "0123456789.,-+e#:\n \"naift_s\r";
    for (int i = 0; i < 6000; ++i) {
        std::string s = kValid;
        const int edits = std::uniform_int_distribution<int>(1, 6)(rng);
        for (int k = 0; k < edits && !s.empty(); ++k) {
            const std::size_t pos = std::uniform_int_distribution<std::size_t>(0, s.size() - 1)(rng);
            const char c = alphabet[std::uniform_int_distribution<std::size_t>(0, sizeof alphabet - 2)(rng)];
            switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
            case 0: s.erase(pos, 1); break;
            case 1: s.insert(pos, 1, c); break;
            case 2: s[pos] = c; break;
            case 3: s[pos] = static_cast<char>(rng()); break;
            default: s.resize(pos); break; // cut off
            }
        }
        feed(s, accepted, rejected);
        if (HasFatalFailure()) return;
    }
    EXPECT_GT(accepted, 100);
    EXPECT_GT(rejected, 100);
}

} // namespace
} // namespace sma
