// Writer -> reader: numbers come back to the bit whatever the locale, and a recording cut at any
// byte opens with every complete row.
#include <gtest/gtest.h>

#include <unistd.h>

#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <locale>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/recording_reader.h"
#include "io/recording_writer.h"

namespace sma {
namespace {

std::filesystem::path tempPath(const std::string& tag) {
    return std::filesystem::temp_directory_path() /
           ("sma_recording_roundtrip_" + tag + "_" + std::to_string(::getpid()) + ".csv");
}

std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

std::uint64_t bits(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

// Rows of awkward doubles: random bit patterns (every exponent), the extremes, -0, subnormals.
std::vector<std::vector<double>> awkwardRows(int n) {
    std::mt19937_64 rng(42);
    const double special[] = {0.0,
                              -0.0,
                              std::numeric_limits<double>::min(),
                              std::numeric_limits<double>::denorm_min(),
                              -std::numeric_limits<double>::denorm_min(),
                              std::numeric_limits<double>::max(),
                              -std::numeric_limits<double>::max(),
                              std::numeric_limits<double>::epsilon(),
                              0.1,
                              1.0 / 3.0,
                              123456789012345678.0,
                              INFINITY,
                              -INFINITY};
    std::vector<std::vector<double>> rows;
    for (int i = 0; i < n; ++i) {
        std::vector<double> r{i * 0.001}; // t_s, non-decreasing
        for (int c = 0; c < 5; ++c) {
            double v;
            do {
                const std::uint64_t b = rng();
                std::memcpy(&v, &b, sizeof v);
            } while (std::isnan(v));
            r.push_back(v);
        }
        r.push_back(special[i % std::size(special)]);
        rows.push_back(r);
    }
    return rows;
}

const std::vector<std::string> kColumns{"t_s", "a", "b", "c", "d", "e", "special"};

void writeRows(const std::filesystem::path& path, const std::vector<std::vector<double>>& rows) {
    RecordingInfo info;
    info.appVersion = "test";
    RecordingWriter w(path.string(), makeRecordingMetadata(info), kColumns);
    for (const auto& r : rows) w.appendRow(r.data(), r.size());
    w.close();
}

void expectBitEqual(const Recording& rec, const std::vector<std::vector<double>>& rows) {
    ASSERT_EQ(rec.columns, kColumns);
    ASSERT_EQ(rec.rows(), rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i)
        for (std::size_t c = 0; c < kColumns.size(); ++c)
            ASSERT_EQ(bits(rec.data[c][i]), bits(rows[i][c])) << "row " << i << " column " << kColumns[c];
}

TEST(RecordingRoundTrip, EveryDoubleComesBackToTheBit) {
    const auto path = tempPath("bits");
    const auto rows = awkwardRows(3000);
    writeRows(path, rows);
    const Recording rec = readRecording(path.string());
    EXPECT_TRUE(rec.warnings.empty());
    expectBitEqual(rec, rows);
    std::filesystem::remove(path);
}

TEST(RecordingRoundTrip, NanComesBackAsNan) {
    const auto path = tempPath("nan");
    {
        RecordingWriter w(path.string(), {}, {"t_s", "x"});
        const double r[] = {0.0, -std::numeric_limits<double>::quiet_NaN()};
        w.appendRow(r, 2);
    }
    const Recording rec = readRecording(path.string());
    EXPECT_TRUE(std::isnan(rec.column("x")->at(0)));
    EXPECT_NE(slurp(path).find("\n0,nan\n"), std::string::npos);
    std::filesystem::remove(path);
}

// A locale that writes 1.234.567,5: what a German desktop would give naive stream code.
struct CommaDecimal : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
    char do_thousands_sep() const override { return '.'; }
    std::string do_grouping() const override { return "\3"; }
};

TEST(RecordingRoundTrip, NumbersDoNotDependOnTheLocale) {
    const std::locale previous = std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));
    const std::string previousC = std::setlocale(LC_ALL, nullptr);
    // A real comma-decimal C locale too, where the system has one.
    for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8"})
        if (std::setlocale(LC_ALL, name)) break;

    const auto path = tempPath("locale");
    const auto rows = awkwardRows(200);
    writeRows(path, rows);
    {
        RecordingWriter w(tempPath("locale2").string(), {}, {"t_s", "x"});
        const double r[] = {1234567.5, 0.5};
        w.appendRow(r, 2);
    }
    const std::string text = slurp(tempPath("locale2"));
    std::ifstream in(path, std::ios::binary); // a stream imbued with the comma locale
    const Recording rec = readRecording(in, path.string());

    std::setlocale(LC_ALL, previousC.c_str());
    std::locale::global(previous);
    EXPECT_NE(text.find("\n1234567.5,0.5\n"), std::string::npos) << text;
    expectBitEqual(rec, rows);
    std::filesystem::remove(path);
    std::filesystem::remove(tempPath("locale2"));
}

TEST(RecordingRoundTrip, ACutAtAnyByteKeepsEveryCompleteRowAndWarnsAboutAPartialOne) {
    const auto path = tempPath("cut");
    const auto rows = awkwardRows(6);
    writeRows(path, rows);
    const std::string full = slurp(path);
    const std::size_t headerEnd = full.find("t_s,") + full.substr(full.find("t_s,")).find('\n') + 1;
    for (std::size_t cut = headerEnd; cut <= full.size(); ++cut) {
        const std::string part = full.substr(0, cut);
        std::size_t complete = 0;
        for (std::size_t i = headerEnd; i < cut; ++i) complete += part[i] == '\n';
        const Recording rec = readRecordingFromString(part, "cut.csv");
        ASSERT_EQ(rec.rows(), complete) << "cut at byte " << cut;
        for (std::size_t i = 0; i < complete; ++i)
            ASSERT_EQ(bits(rec.data[1][i]), bits(rows[i][1])) << "cut at byte " << cut;
        const bool partial = part.back() != '\n';
        ASSERT_EQ(rec.warnings.size(), partial ? 1u : 0u) << "cut at byte " << cut;
        if (partial) {
            // Three metadata lines, the header on line 4, then the rows.
            const std::string where = "cut.csv:" + std::to_string(4 + complete + 1) + ":";
            ASSERT_NE(rec.warnings[0].find(where), std::string::npos) << rec.warnings[0];
        }
    }
    std::filesystem::remove(path);
}

} // namespace
} // namespace sma
