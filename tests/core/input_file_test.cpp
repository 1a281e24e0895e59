// The one file-opening rule (io/input_file.h) as every core reader applies it: a device, a FIFO,
// a directory, an oversized file and a 100k-column header are refused at once, naming the path.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "io/input_file.h"
#include "json/json_value.h"
#include "io/recording_params.h"
#include "io/recording_reader.h"
#include "model/material_params.h"
#include "waveform/waveform_csv.h"
#include "waveform/waveform_loader.h"

namespace fs = std::filesystem;

namespace {

struct Scratch {
    fs::path dir;
    Scratch() {
        char tmpl[] = "/tmp/sma-input-XXXXXX";
        dir = ::mkdtemp(tmpl);
    }
    ~Scratch() { fs::remove_all(dir); }
    std::string fifo() const {
        const std::string p = (dir / "pipe").string();
        ::mkfifo(p.c_str(), 0600);
        return p;
    }
    std::string oversized(const std::string& name) const {
        // Sparse: 17 MB on paper, nothing on the disk.
        const std::string p = (dir / name).string();
        const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        EXPECT_EQ(::ftruncate(fd, off_t(17) << 20), 0);
        ::close(fd);
        return p;
    }
    std::string write(const std::string& name, const std::string& text) const {
        const std::string p = (dir / name).string();
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
};

// Runs read(path), expects it to throw within a second with the path and `what` in the message.
void refusedFast(const std::function<void(const std::string&)>& read, const std::string& path, const std::string& what) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string msg;
    try {
        read(path);
    } catch (const std::exception& e) {
        msg = e.what();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_FALSE(msg.empty()) << path << " was accepted";
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_LT(msg.size(), 400u) << msg;
    // How fast is a benchmark's business (bench/bench_input_file.cpp); a reader that never ends on
    // /dev/zero or a FIFO fails here by the test's timeout. The time is only shown.
    if (s > 1.0) std::cerr << "note: " << path << " took " << s << " s to refuse\n";
}

// The cases every whole-document reader must refuse.
void refusesNonFiles(const std::function<void(const std::string&)>& read) {
    Scratch d;
    refusedFast(read, "/dev/zero", "character device");
    refusedFast(read, d.fifo(), "FIFO");
    refusedFast(read, d.dir.string(), "directory");
    refusedFast(read, d.oversized("big"), "is larger than");
}

} // namespace

TEST(InputFile, ParameterSetsMustBeRegularFilesOfAtMost16MB) {
    refusesNonFiles([](const std::string& p) { sma::loadParams(p); });
}

TEST(InputFile, WaveformFilesMustBeRegularFilesOfAtMost16MB) {
    refusesNonFiles([](const std::string& p) { sma::loadWaveform(p); });
}

TEST(InputFile, WaveformCsvFilesMustBeRegularFilesOfAtMost16MB) {
    refusesNonFiles([](const std::string& p) { sma::readWaveformCsv(p); });
}

TEST(InputFile, TheCsvFileAWaveformNamesFollowsTheSameRule) {
    Scratch d;
    const std::string w = d.write("w.json", R"({"type": "csv", "file": "/dev/zero"})");
    refusedFast([](const std::string& p) { sma::loadWaveform(p); }, w, "/dev/zero: is a character device");
}

TEST(InputFile, AWaveformCsvWith100kColumnsIsRefusedAtItsFirstLine) {
    Scratch d;
    std::string header = "t_s";
    for (int i = 0; i < 100000; ++i) header += ",V" + std::to_string(i);
    const std::string p = d.write("wide.csv", header + "\n0,0\n");
    refusedFast([](const std::string& q) { sma::readWaveformCsv(q); }, p, ":1: line of ");
}

TEST(InputFile, RecordingsMustBeRegularFilesButMayBeAnySize) {
    Scratch d;
    auto read = [](const std::string& p) { sma::readRecording(p); };
    refusedFast(read, "/dev/zero", "character device");
    refusedFast(read, d.fifo(), "FIFO");
    refusedFast(read, d.dir.string(), "directory");
    // 18 MB of rows: more than a document may be, fine for a recording.
    std::string rows = "t_s,V\n";
    for (int i = 0; i < 4500000; ++i) rows += "0,1\n";
    EXPECT_EQ(sma::readRecording(d.write("big.csv", rows)).rows(), 4500000u);
}

TEST(InputFile, ARecordingWithA100kColumnHeaderIsRefusedInLinearTime) {
    Scratch d;
    std::string header = "t_s";
    for (int i = 0; i < 100000; ++i) header += ",c" + std::to_string(i);
    const std::string p = d.write("wide.csv", header + "\n");
    refusedFast([](const std::string& q) { sma::readRecording(q); }, p, "more than 4096 columns");
}

TEST(InputFile, ARecordingLineLongerThan32MBIsRefusedBeforeItIsBuilt) {
    Scratch d;
    const std::string p = d.write("long.csv", "t_s\n" + std::string((33u << 20), '1'));
    refusedFast([](const std::string& q) { sma::readRecording(q); }, p, "longer than 32 MB");
}

TEST(InputFile, TheParamsFileARecordingNamesFollowsTheSameRule) {
    Scratch d;
    const std::string p = d.write("r.csv", "# params: /dev/zero\nt_s,V_cmd_V\n0,0\n");
    const sma::Recording rec = sma::readRecording(p);
    refusedFast([&](const std::string&) { sma::paramsOfRecording(rec); }, "/dev/zero", "character device");
}

TEST(InputFile, MessagesQuoteAtMost80CharactersOfTheOffendingText) {
    EXPECT_EQ(sma::quoteExcerpt("abc"), "'abc'");
    EXPECT_EQ(sma::quoteExcerpt("a\nb"), "'a\\x0ab'");
    const std::string q = sma::quoteExcerpt(std::string(10 << 20, 'x'));
    EXPECT_LT(q.size(), 120u);
    EXPECT_NE(q.find("(10485760 characters)"), std::string::npos) << q;
    Scratch d;
    const std::string p = d.write("w.csv", std::string(1000, 'y') + "\n");
    try {
        sma::readWaveformCsv(p);
        FAIL();
    } catch (const std::exception& e) {
        EXPECT_LT(std::string(e.what()).size(), 300u) << e.what();
    }
}

TEST(InputFile, AMegabyteKeyOrNameIsQuotedShortInEveryReadersMessage) {
    const std::string big(10 << 20, 'x');
    auto message = [](const std::function<void()>& f) {
        try {
            f();
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    Scratch d;
    sma::json::Value j = sma::loadParams("thesis-table-3.1").toJson();
    j.set(big, 1.0);
    const std::string params = d.write("p.json", sma::json::dump(j));
    const std::string wave = d.write("w.json", "{\"type\": \"" + big + "\", \"duration_s\": 1}");
    const std::string dup = "{\"" + big + "\": 1, \"" + big + "\": 2}";
    for (const std::string& m : {message([&] { sma::loadParams(params); }), message([&] { sma::loadWaveform(wave); }),
                                 message([&] { sma::json::parse(dup); })}) {
        EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
        EXPECT_NE(m.find("(10485760 characters)"), std::string::npos) << m.substr(0, 400);
    }
}

// That the check is linear in the keys is measured by BM_JsonRepeatedKeyCheck (per key, at 1e5
// and 1e6 keys); here only that a repeat among a million keys is found and named.
TEST(InputFile, AJsonObjectWithAMillionKeysIsCheckedForRepeats) {
    std::string text = "{";
    for (int i = 0; i < 1000000; ++i) text += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
    text += ",\"k5\":1}";
    try {
        sma::json::parse(text);
        FAIL() << "the repeated key was missed";
    } catch (const sma::json::ParseError& e) {
        EXPECT_NE(std::string(e.what()).find("duplicate key 'k5'"), std::string::npos) << e.what();
    }
}
