// The recordings a batch's --in values name (io/recording_inputs.h): folders expand to their
// *.csv in name order, nothing is dropped without a word.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "io/recording_inputs.h"

using namespace sma;
namespace fs = std::filesystem;

namespace {
struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("sma_recording_inputs_" + std::to_string(::getpid()));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string file(const std::string& name) const {
        std::ofstream(path / name) << "t_s\n0\n";
        return (path / name).string();
    }
};
} // namespace

TEST(RecordingInputs, AFolderIsItsCsvFilesInNameOrder) {
    TempDir d;
    const std::string b = d.file("b.csv"), a = d.file("a.CSV");
    d.file("notes.txt");
    d.file("session.json");
    fs::create_directories(d.path / "sub");
    std::ofstream(d.path / "sub" / "c.csv") << "t_s\n0\n";
    EXPECT_EQ(recordingsInFolder(d.path.string()), (std::vector<std::string>{a, b}));
    const RecordingInputs in = expandRecordingInputs({d.path.string()});
    EXPECT_TRUE(in.batch);
    EXPECT_EQ(in.files, (std::vector<std::string>{a, b}));
    EXPECT_TRUE(in.problems.empty());
}

TEST(RecordingInputs, OneFileIsNoBatchSeveralAreAndNoneIsDroppedSilently) {
    TempDir d;
    const std::string a = d.file("a.csv"), b = d.file("b.csv");
    EXPECT_FALSE(expandRecordingInputs({a}).batch);
    const RecordingInputs in = expandRecordingInputs({b, a, (d.path / "." / "b.csv").string(), "/nonexistent/x.csv"});
    EXPECT_TRUE(in.batch);
    EXPECT_EQ(in.files, (std::vector<std::string>{b, a}));  // the order given
    ASSERT_EQ(in.notes.size(), 1u);                         // b twice: analysed once, said so
    EXPECT_NE(in.notes[0].find("named twice"), std::string::npos);
    ASSERT_EQ(in.problems.size(), 1u);
    EXPECT_EQ(in.problems[0].path, "/nonexistent/x.csv");
}

TEST(RecordingInputs, AnEmptyFolderIsAProblemNamingIt) {
    TempDir d;
    d.file("readme.txt");
    const RecordingInputs in = expandRecordingInputs({d.path.string()});
    EXPECT_TRUE(in.files.empty());
    ASSERT_EQ(in.problems.size(), 1u);
    EXPECT_EQ(in.problems[0].path, d.path.string());
    EXPECT_NE(in.problems[0].message.find("no recording"), std::string::npos);
}
