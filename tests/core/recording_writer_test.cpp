// RecordingWriter: the header it writes, its checks, when it flushes, and that a killed process keeps
// everything but (at most) its last second.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "io/recording_reader.h"
#include "io/recording_writer.h"
#include "allocation_counter.h"
#include "small_tmpfs.h"

namespace sma {
namespace {

std::filesystem::path tempPath(const std::string& tag) {
    return std::filesystem::temp_directory_path() /
           ("sma_recording_writer_" + tag + "_" + std::to_string(::getpid()) + ".csv");
}

RecordingInfo infoWithVersion(const std::string& version) {
    RecordingInfo info;
    info.appVersion = version;
    return info;
}

std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

TEST(RecordingWriter, WritesMetadataLinesThenTheHeaderRow) {
    const auto path = tempPath("header");
    {
        RecordingWriter w(path.string(), {{"app_version", "0.1.0"}, {"params", "thesis\nline two"}},
                          {"t_s", "R_meas_ohm"});
        const double row[] = {0.0, 33.5};
        w.appendRow(row, 2);
    }
    EXPECT_EQ(slurp(path), "# format_version: 1\n"
                           "# app_version: 0.1.0\n"
                           "# params: thesis line two\n"
                           "t_s,R_meas_ohm\n"
                           "0,33.5\n");
    std::filesystem::remove(path);
}

TEST(RecordingWriter, KeepsTheCallersFormatVersionLine) {
    const auto path = tempPath("version");
    RecordingWriter w(path.string(), makeRecordingMetadata(infoWithVersion("0.1.0")), {"t_s"});
    w.close();
    const Recording r = readRecording(path.string());
    ASSERT_GE(r.metadata.size(), 3u);
    EXPECT_EQ(r.metadata[0].first, "format_version");
    EXPECT_EQ(r.metadata[1], (std::pair<std::string, std::string>{"app_version", "0.1.0"}));
    EXPECT_EQ(r.metadata[2].first, "start_time_utc");
    EXPECT_EQ(slurp(path).find("format_version", 20), std::string::npos); // only once
    std::filesystem::remove(path);
}

TEST(RecordingWriter, StartTimeIsIso8601UtcWithZ) {
    using namespace std::chrono;
    const system_clock::time_point t = sys_days{year{2024} / 5 / 1} + hours{13} + minutes{2} + seconds{3} +
                                       milliseconds{45};
    EXPECT_EQ(formatUtcTimestamp(t), "2024-05-01T13:02:03.045Z");
    const system_clock::time_point before1970 = sys_days{year{1969} / 12 / 31} + hours{23} + minutes{59} +
                                                seconds{59} + milliseconds{500};
    EXPECT_EQ(formatUtcTimestamp(before1970), "1969-12-31T23:59:59.500Z");
}

TEST(RecordingWriter, MetadataHelperListsTheStandardKeysInOrderAndSkipsEmptyOnes) {
    RecordingInfo info;
    info.appVersion = "0.1.0";
    info.params = "thesis-table-3.1";
    info.device = "sim";
    const RecordingMetadata m = makeRecordingMetadata(info);
    ASSERT_EQ(m.size(), 5u);
    EXPECT_EQ(m[0], (std::pair<std::string, std::string>{"format_version", "1"}));
    EXPECT_EQ(m[2].first, "start_time_utc");
    EXPECT_EQ(m[2].second.back(), 'Z');
    EXPECT_EQ(m[3].first, "params");
    EXPECT_EQ(m[4].first, "device");
}

TEST(RecordingWriter, OpenFailureNamesThePath) {
    try {
        RecordingWriter w("/nonexistent/dir/run.csv", {}, {"t_s"});
        FAIL() << "opened";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/run.csv"), std::string::npos) << e.what();
    }
}

TEST(RecordingWriter, RejectsColumnNamesAndKeysThatWouldNotReadBack) {
    const auto path = tempPath("bad");
    for (const auto& cols : std::vector<std::vector<std::string>>{
             {}, {"t_s", ""}, {"t_s", "a,b"}, {"t_s", "#x"}, {"t_s", "a\nb"}, {"t_s", "R", "R"}, {" t_s"}})
        EXPECT_THROW(RecordingWriter(path.string(), {}, cols), std::invalid_argument);
    for (const char* key : {"", "two words", "event", "a:b"})
        EXPECT_THROW(RecordingWriter(path.string(), {{key, "v"}}, {"t_s"}), std::invalid_argument) << key;
    std::filesystem::remove(path);
}

TEST(RecordingWriter, RejectsARowOfTheWrongLengthAndUseWhenClosed) {
    const auto path = tempPath("len");
    RecordingWriter w(path.string(), {}, {"t_s", "a"});
    const double row[] = {1, 2, 3};
    EXPECT_THROW(w.appendRow(row, 3), std::invalid_argument);
    w.close();
    EXPECT_FALSE(w.isOpen());
    EXPECT_THROW(w.appendRow(row, 2), std::logic_error);
    EXPECT_NO_THROW(w.close()); // closing twice is harmless
    std::filesystem::remove(path);
}

TEST(RecordingWriter, AppendRowDoesNotAllocate) {
    {   // the counter must see a heap allocation, or a zero below would prove nothing
        const long before = sma::test::allocationCount();
        std::string probe(1000, 'x'); // too long for the small-string buffer
        asm volatile("" : : "r"(probe.data()) : "memory");
        ASSERT_GT(sma::test::allocationCount(), before);
    }
    const auto path = tempPath("alloc");
    RecordingWriter w(path.string(), {}, {"t_s", "a", "b", "c", "d", "e"});
    double row[] = {0, -2.2250738585072014e-308, 1.0 / 3.0, 1e300, NAN, -INFINITY};
    const std::size_t capacity = w.bufferCapacity();
    const long before = sma::test::allocationCount();
    for (int i = 0; i < 20000; ++i) { // ~2.6 MB: the buffer is written out dozens of times
        row[0] = i * 1e-3;
        w.appendRow(row, 6);
    }
    EXPECT_EQ(sma::test::allocationCount() - before, 0);
    EXPECT_EQ(w.bufferCapacity(), capacity);
    w.close();
    EXPECT_EQ(readRecording(path.string()).rows(), 20000u);
    std::filesystem::remove(path);
}

TEST(RecordingWriter, RowsReachTheFileWithinASecondWithoutAnExplicitFlush) {
    const auto path = tempPath("second");
    RecordingWriter w(path.string(), {}, {"t_s", "a"});
    const double r0[] = {0.0, 1.0};
    w.appendRow(r0, 2);
    std::this_thread::sleep_for(std::chrono::milliseconds(1050));
    const double r1[] = {1.05, 2.0};
    w.appendRow(r1, 2); // more than a second since the header was written: both rows go out
    EXPECT_EQ(readRecording(path.string()).rows(), 2u);
    w.close();
    std::filesystem::remove(path);
}

TEST(RecordingWriter, FlushIfDueWaitsForTheSecondAndFlushDoesNot) {
    const auto path = tempPath("due");
    RecordingWriter w(path.string(), {}, {"t_s"});
    const double r0[] = {0.0};
    w.appendRow(r0, 1);
    EXPECT_FALSE(w.flushIfDue());
    EXPECT_EQ(readRecording(path.string()).rows(), 0u); // still buffered
    w.flush();
    EXPECT_EQ(readRecording(path.string()).rows(), 1u);
    std::this_thread::sleep_for(std::chrono::milliseconds(1010));
    EXPECT_TRUE(w.flushIfDue());
    std::filesystem::remove(path);
}

TEST(RecordingWriter, DestructorClosesAndMoveKeepsTheFile) {
    const auto path = tempPath("move");
    {
        RecordingWriter a(path.string(), {}, {"t_s"});
        const double r[] = {1.0};
        a.appendRow(r, 1);
        RecordingWriter b = std::move(a);
        EXPECT_FALSE(a.isOpen());
        EXPECT_TRUE(b.isOpen());
        b.appendRow(r, 1);
        EXPECT_EQ(b.rowsWritten(), 2u);
    }
    EXPECT_EQ(readRecording(path.string()).rows(), 2u);
    std::filesystem::remove(path);
}

TEST(RecordingWriter, EventsAndCommentsKeepTheirPlaceBetweenRows) {
    const auto path = tempPath("events");
    {
        RecordingWriter w(path.string(), {}, {"t_s", "V_cmd_V"});
        const double r0[] = {0.0, 0.0}, r1[] = {12.5, 7.0};
        w.appendRow(r0, 2);
        w.appendEvent(12.5, "heater on\n(step)");
        w.appendComment("operator note");
        w.appendRow(r1, 2);
    }
    EXPECT_EQ(slurp(path), "# format_version: 1\nt_s,V_cmd_V\n0,0\n# event: t=12.5 heater on (step)\n"
                           "# operator note\n12.5,7\n");
    const Recording r = readRecording(path.string());
    ASSERT_EQ(r.events.size(), 1u);
    EXPECT_EQ(r.events[0].t_s, 12.5);
    EXPECT_EQ(r.events[0].text, "heater on (step)");
    EXPECT_EQ(r.events[0].line, 4u);
    EXPECT_EQ(r.comments, std::vector<std::string>{"operator note"});
    EXPECT_EQ(r.rows(), 2u);
    std::filesystem::remove(path);
}

TEST(RecordingWriter, SigkilledWriterLosesAtMostItsLastSecond) {
    // The child writes a numbered row every 5 ms (~30 bytes, so the 64 KiB buffer never fills: only
    // the one-second flush can put rows in the file) and is killed without warning.
    const auto path = tempPath("kill");
    struct RemoveAtEnd {
        std::filesystem::path p;
        ~RemoveAtEnd() { std::filesystem::remove(p); }
    } cleanup{path};
    const auto t0 = std::chrono::steady_clock::now(); // CLOCK_MONOTONIC: the same clock in the child
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        try {
            RecordingWriter w(path.string(), {}, {"t_s", "n"});
            for (long n = 0;; ++n) {
                const double row[] = {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                                      static_cast<double>(n)};
                w.appendRow(row, 2);
                ::usleep(5000);
            }
        } catch (...) {
        }
        ::_exit(3);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2600));
    const double tKill = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child exited by itself (status " << status << ")";

    const std::string text = slurp(path);
    const Recording r = readRecording(path.string());
    ASSERT_GT(r.rows(), 0u) << "nothing was flushed";
    const auto& t = *r.column("t_s");
    const auto& n = *r.column("n");
    for (std::size_t i = 0; i < r.rows(); ++i) ASSERT_EQ(n[i], static_cast<double>(i)) << "a row is missing";
    // Rows up to a second before the kill are there (0.3 s slack for a busy machine).
    EXPECT_GE(t.back(), tKill - 1.0 - 0.3) << "last row at " << t.back() << " s, killed at " << tKill << " s";
    if (!text.empty() && text.back() != '\n') {
        ASSERT_FALSE(r.warnings.empty()) << "the file ends mid-line but there is no warning";
    }

    // The same file cut mid-row (what a machine crash during the write leaves) still opens with every
    // complete row and a warning naming the cut line.
    {
        std::ofstream f(path, std::ios::binary | std::ios::app);
        f << "99.12";
    }
    const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    const Recording cut = readRecording(path.string());
    EXPECT_EQ(cut.rows(), r.rows());
    ASSERT_EQ(cut.warnings.size(), 1u);
    EXPECT_NE(cut.warnings[0].find(path.string() + ":" + std::to_string(lines + 1) + ":"), std::string::npos)
        << cut.warnings[0];
}

} // namespace
} // namespace sma

TEST(RecordingWriter, AFullDiskStillTakesTheClosingEventAndZeroRow) {
    // The disk fills mid-run: the row that does not fit fails with "disk full", and the stop
    // event and the 0 V row still reach the file (the writer kept room for them).
    sma::test::SmallTmpfs fs("128k");
    if (!fs.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    const std::string path = fs.dir + "/rec.csv";
    sma::RecordingWriter w(path, {}, {"t_s", "V_cmd_V", "R_meas_ohm"});
    ASSERT_TRUE(w.hasClosingReserve());
    std::string error;
    double t = 0;
    for (int i = 0; i < 1000000 && error.empty(); ++i) {
        t = i * 0.001;
        const double row[] = {t, 6.123456789, 8.0 + 1e-7 * i};
        try {
            w.appendRow(row, 3);
            w.flush(); // every row to the disk at once, so it fills within the loop
        } catch (const std::runtime_error& e) {
            error = e.what();
        }
    }
    ASSERT_FALSE(error.empty()) << "the 128 kB disk never filled";
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find("disk full"), std::string::npos) << error;
    EXPECT_TRUE(w.diskFull());
    w.appendEvent(t, "stop: recording failed: disk full");
    const double zero[] = {t, 0.0, std::nan("")};
    w.appendRow(zero, 3);
    ASSERT_NO_THROW(w.close());
    const auto rec = sma::readRecording(path);
    ASSERT_GT(rec.rows(), 1000u);
    EXPECT_EQ(rec.column("V_cmd_V")->back(), 0.0);
    EXPECT_EQ(rec.column("V_cmd_V")->at(rec.rows() - 2), 6.123456789);
    ASSERT_FALSE(rec.events.empty());
    EXPECT_EQ(rec.events.back().text, "stop: recording failed: disk full");
    EXPECT_TRUE(rec.warnings.empty()); // no cut line: whole rows only
}
