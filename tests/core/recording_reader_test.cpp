// Reading recordings: what is accepted (other tools' files, cut-off files) and what is rejected, with
// file, line and column in the message.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "io/recording_params.h"
#include "io/recording_reader.h"
#include "json/json_value.h"

namespace sma {
namespace {

// Runs the reader and returns the RecordingError message ("" if it did not throw).
std::string errorOf(const std::string& text, const std::string& name = "run.csv") {
    try {
        readRecordingFromString(text, name);
    } catch (const RecordingError& e) {
        return e.what();
    }
    return "";
}

TEST(RecordingReader, ReadsMetadataColumnsAndRowsColumnMajor) {
    const Recording r = readRecordingFromString("# format_version: 1\n"
                                                "# app_version: 0.1.0\n"
                                                "# start_time_utc: 2024-05-01T12:00:00.000Z\n"
                                                "t_s,V_cmd_V,R_meas_ohm\n"
                                                "0,0,33.5\n"
                                                "0.01,0.5,33.25\n",
                                                "run.csv");
    EXPECT_EQ(r.source, "run.csv");
    ASSERT_EQ(r.metadata.size(), 3u);
    EXPECT_EQ(r.metadata[1].first, "app_version");
    EXPECT_EQ(r.meta("start_time_utc").value(), "2024-05-01T12:00:00.000Z");
    EXPECT_FALSE(r.meta("device").has_value());
    EXPECT_EQ(r.columns, (std::vector<std::string>{"t_s", "V_cmd_V", "R_meas_ohm"}));
    EXPECT_EQ(r.rows(), 2u);
    ASSERT_NE(r.column("R_meas_ohm"), nullptr);
    EXPECT_EQ(*r.column("R_meas_ohm"), (std::vector<double>{33.5, 33.25}));
    EXPECT_EQ(r.column("V_sma_V"), nullptr);
    EXPECT_TRUE(r.warnings.empty());
}

TEST(RecordingReader, OpensAPlainCsvWithoutMetadata) {
    const Recording r = readRecordingFromString("t_s,R_meas_ohm\n0,1\n1,2\n");
    EXPECT_TRUE(r.metadata.empty());
    EXPECT_EQ(r.rows(), 2u);
}

TEST(RecordingReader, KeepsUnknownKeysAndColumnsAndOtherCommentsInOrder) {
    const Recording r = readRecordingFromString("# exported by labtool 3\n"
                                                "# operator: jdoe\n"
                                                "# format_version: 1\n"
                                                "# humidity_pct: 40\n"
                                                "t_s,strain_gauge_uV,R_meas_ohm\n"
                                                "# halfway comment\n"
                                                "0,12,1\n");
    ASSERT_EQ(r.metadata.size(), 3u);
    EXPECT_EQ(r.metadata[0], (std::pair<std::string, std::string>{"operator", "jdoe"}));
    EXPECT_EQ(r.metadata[2], (std::pair<std::string, std::string>{"humidity_pct", "40"}));
    EXPECT_EQ(r.comments, (std::vector<std::string>{"exported by labtool 3", "halfway comment"}));
    ASSERT_NE(r.column("strain_gauge_uV"), nullptr);
    EXPECT_EQ(r.column("strain_gauge_uV")->at(0), 12.0);
}

TEST(RecordingReader, AcceptsCrlfBlanksQuotesBomAndBlankLines) {
    const Recording r = readRecordingFromString("\xEF\xBB\xBF# format_version: 1\r\n"
                                                "\r\n"
                                                " \"t_s\" , \"R_meas_ohm\"\r\n"
                                                "  0 , \"+1.5\" \r\n"
                                                "\r\n"
                                                "1e-3,  -2E2\r\n");
    EXPECT_EQ(r.meta("format_version").value(), "1");
    EXPECT_EQ(r.columns, (std::vector<std::string>{"t_s", "R_meas_ohm"}));
    EXPECT_EQ(*r.column("R_meas_ohm"), (std::vector<double>{1.5, -200.0}));
    EXPECT_EQ(r.column("t_s")->at(1), 1e-3);
}

TEST(RecordingReader, EmptyCellsAndNanAreNotANumber) {
    const Recording r = readRecordingFromString("t_s,a,b\n0,,nan\n1,NaN,inf\n2,-inf,\n");
    const auto& a = *r.column("a");
    const auto& b = *r.column("b");
    EXPECT_TRUE(std::isnan(a[0]) && std::isnan(b[0]) && std::isnan(a[1]) && std::isnan(b[2]));
    EXPECT_EQ(b[1], INFINITY);
    EXPECT_EQ(a[2], -INFINITY);
}

TEST(RecordingReader, KeepsEventsBeforeAndAfterTheHeader) {
    const Recording r = readRecordingFromString("# event: t=0 armed\n"
                                                "t_s,x\n"
                                                "0,1\n"
                                                "# event: t=12.5 heater on: 7 V\n"
                                                "13,2\n"
                                                "#event:t=14\n");
    ASSERT_EQ(r.events.size(), 3u);
    EXPECT_EQ(r.events[0].t_s, 0.0);
    EXPECT_EQ(r.events[0].text, "armed");
    EXPECT_EQ(r.events[1].t_s, 12.5);
    EXPECT_EQ(r.events[1].text, "heater on: 7 V");
    EXPECT_EQ(r.events[1].line, 4u);
    EXPECT_EQ(r.events[2].t_s, 14.0);
    EXPECT_EQ(r.events[2].text, "");
    EXPECT_TRUE(r.metadata.empty()); // "event" is never a metadata key
}

TEST(RecordingReader, KeepsAnEventWithoutTimeAndWarns) {
    const Recording r = readRecordingFromString("t_s,x\n# event: lid opened\n");
    ASSERT_EQ(r.events.size(), 1u);
    EXPECT_TRUE(std::isnan(r.events[0].t_s));
    EXPECT_EQ(r.events[0].text, "lid opened");
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("<string>:2:"), std::string::npos) << r.warnings[0];
}

TEST(RecordingReader, NamesAnUnnamedColumnAndWarns) {
    const Recording r = readRecordingFromString(",t_s\n0,0\n", "pandas.csv");
    EXPECT_EQ(r.columns[0], "column_1");
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("pandas.csv:1:"), std::string::npos);
}

TEST(RecordingReader, WarnsAboutANewerFormatVersionButReadsIt) {
    const Recording r = readRecordingFromString("# format_version: 2\nt_s\n0\n");
    EXPECT_EQ(r.rows(), 1u);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("format_version 2"), std::string::npos);
}

TEST(RecordingReader, CutOffLastLineIsDroppedWithAWarningNamingIt) {
    // Too few cells, an unreadable cell, and a time going back: each only because the line was cut.
    for (const char* last : {"2,5", "2,5e", "0.", "2,\"5", "2,5,6,", "0.5,1,2"}) {
        const std::string text = std::string("t_s,a,b\n0,1,2\n1,3,4\n") + last;
        const Recording r = readRecordingFromString(text, "cut.csv");
        EXPECT_EQ(r.rows(), 2u) << last;
        ASSERT_EQ(r.warnings.size(), 1u) << last;
        EXPECT_NE(r.warnings[0].find("cut.csv:4:"), std::string::npos) << r.warnings[0];
        EXPECT_NE(r.warnings[0].find("cut off"), std::string::npos) << r.warnings[0];
    }
}

TEST(RecordingReader, UnterminatedLastRowOfAWriterFileIsDroppedEvenIfItParses) {
    // A RecordingWriter ends every row, so a missing end of line means the number may be cut short.
    const Recording r = readRecordingFromString("# format_version: 1\nt_s,a\n0,1\n1,2.25", "ours.csv");
    EXPECT_EQ(r.rows(), 1u);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("ours.csv:4:"), std::string::npos) << r.warnings[0];
}

TEST(RecordingReader, ForeignFileWithoutFinalNewlineKeepsItsLastRow) {
    const Recording r = readRecordingFromString("t_s,a\n0,1\n1,2.25");
    EXPECT_EQ(r.rows(), 2u);
    EXPECT_TRUE(r.warnings.empty());
}

TEST(RecordingReader, ReportsAnUnreadableCellWithFileLineAndColumn) {
    try {
        readRecordingFromString("# format_version: 1\nt_s,V_cmd_V,V_T_V\n0,1,2\n1,2, abc\n3,4,5\n", "run.csv");
        FAIL() << "accepted";
    } catch (const RecordingError& e) {
        EXPECT_STREQ(e.what(), "run.csv:4: column 3 (V_T_V): 'abc' is not a number");
        EXPECT_EQ(e.file(), "run.csv");
        EXPECT_EQ(e.line(), 4u);
        EXPECT_EQ(e.column(), 3u);
        EXPECT_EQ(e.character(), 5u); // the cell " abc" starts at the 5th character of "1,2, abc"
    }
}

TEST(RecordingReader, EveryMalformedCaseNamesFileAndLine) {
    struct Case {
        const char* text;
        const char* expected; // a substring of the message
    };
    const Case cases[] = {
        {"t_s,a\n0,1\n1\n2,3\n", "run.csv:3: 1 cell but the header (line 1) has 2 columns"},
        {"t_s,a\n0,1,2\n", "run.csv:2: 3 cells but the header (line 1) has 2 columns"},
        {"t_s,a\n0,1.5x\n", "run.csv:2: column 2 (a): '1.5x' is not a number"},
        {"t_s,a\n0,1,5\n", "run.csv:2: 3 cells"},
        {"t_s,a\n0,1e999\n", "run.csv:2: column 2 (a): '1e999' is out of range"},
        {"t_s,a\n0,0x10\n", "run.csv:2: column 2 (a): '0x10' is not a number"},
        {"t_s,a\n0,1\n0.5,2\n0.4,3\n", "run.csv:4: column 1 (t_s): time '0.4' goes back from line 3"},
        {"t_s,a\n,1\n", "run.csv:2: column 1 (t_s): the time must be a finite number"},
        {"t_s,a\nnan,1\n", "run.csv:2: column 1 (t_s): the time must be a finite number"},
        {"t_s,a\ninf,1\n", "run.csv:2: column 1 (t_s): the time must be a finite number"},
        {"t_s,a,R,a\n", "run.csv:1: column 4 (a) repeats the name of column 2"},
        {"# format_version: 1\n\n# nothing else\n", "run.csv: no header row"},
        {"", "run.csv: the file is empty"},
        {"t_s,a\n0,\x01\n", "run.csv:2: column 2 (a): '\\x01' is not a number"},
        {"t_s,a\n0,+-1\n", "run.csv:2: column 2 (a): '+-1' is not a number"},
    };
    for (const Case& c : cases) {
        const std::string msg = errorOf(c.text);
        EXPECT_NE(msg.find(c.expected), std::string::npos) << "input: " << c.text << "\nmessage: " << msg;
    }
}

TEST(RecordingReader, MalformedLineInTheMiddleIsAnErrorNotAWarning) {
    // Only the last, unterminated line may be cut; a bad complete line is real damage.
    EXPECT_NE(errorOf("t_s,a\n0,1\n1,2e\n2,3\n").find("run.csv:3"), std::string::npos);
    EXPECT_NE(errorOf("t_s,a\n0,1\n1,2,\n").find("run.csv:3"), std::string::npos);
}

TEST(RecordingReader, ReadsFromAStreamAndAFile) {
    std::istringstream in("t_s,a\n0,1\n1,2");
    EXPECT_EQ(readRecording(in, "stream.csv").rows(), 2u);

    const auto path = std::filesystem::temp_directory_path() /
                      ("sma_recording_reader_" + std::to_string(::getpid()) + ".csv");
    {
        std::ofstream f(path, std::ios::binary);
        f << "# format_version: 1\nt_s,a\n0,1\n1,2\n1,3";
    }
    const Recording r = readRecording(path.string());
    EXPECT_EQ(r.source, path.string());
    EXPECT_EQ(r.rows(), 2u);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find(path.string() + ":5:"), std::string::npos) << r.warnings[0];
    std::filesystem::remove(path);
}

TEST(RecordingReader, MissingFileErrorNamesThePath) {
    try {
        readRecording("/nonexistent/dir/run.csv");
        FAIL() << "accepted";
    } catch (const RecordingError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/run.csv: cannot open"), std::string::npos) << e.what();
    }
    try {
        readRecording(std::filesystem::temp_directory_path().string());
        FAIL() << "accepted a directory";
    } catch (const RecordingError& e) {
        EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
    }
}

TEST(RecordingReader, RequireColumnsNamesTheMissingOnesAndTheFile) {
    const Recording r = readRecordingFromString("t_s,V_cmd_V\n0,1\n", "run.csv");
    EXPECT_NO_THROW(requireColumns(r, {"t_s", "V_cmd_V"}));
    try {
        requireColumns(r, {"t_s", "R_meas_ohm", "delta_meas_mm"});
        FAIL() << "accepted";
    } catch (const RecordingError& e) {
        EXPECT_NE(std::string(e.what()).find("run.csv: missing column(s) R_meas_ohm, delta_meas_mm"),
                  std::string::npos)
            << e.what();
    }
    try {
        requireColumns(r, std::vector<std::string>{"xi_true"}, "/data/other.csv");
        FAIL() << "accepted";
    } catch (const RecordingError& e) {
        EXPECT_NE(std::string(e.what()).find("/data/other.csv: missing column(s) xi_true"), std::string::npos);
    }
}

} // namespace
} // namespace sma

TEST(RecordingParams, ANamedSetWinsThenTheEmbeddedCopyThenTheThesisDefault) {
    sma::Recording rec;
    rec.source = "r.csv";
    std::string label;
    EXPECT_EQ(sma::paramsOfRecording(rec, &label).name, "thesis-table-3.1");
    EXPECT_EQ(label, "thesis-table-3.1");
    sma::MaterialParams edited = sma::loadParams("thesis-table-6.1");
    edited.convection.scale = 0.9;
    rec.metadata.emplace_back("params", "thesis-table-6.1 (edited)"); // a name that does not load
    rec.metadata.emplace_back("params_json", sma::json::dump(edited.toJson(), -1));
    EXPECT_DOUBLE_EQ(sma::paramsOfRecording(rec, &label).convection.scale, 0.9);
    EXPECT_EQ(label, "params_json of r.csv");
    rec.metadata.front().second = "thesis-table-6.1";
    EXPECT_DOUBLE_EQ(sma::paramsOfRecording(rec, &label).convection.scale, 1.0);
    EXPECT_EQ(label, "thesis-table-6.1");
}

TEST(RecordingParams, MeasurementVarianceIsTheRecordedNoiseSquaredElseTheFallback) {
    sma::Recording rec;
    EXPECT_DOUBLE_EQ(sma::measurementVarianceOfRecording(rec, 0.0025), 0.0025);
    rec.metadata.emplace_back("noise_R_ohm", "0.3");
    EXPECT_NEAR(sma::measurementVarianceOfRecording(rec, 0.0025), 0.09, 1e-12);
    // A value that is not a number is an error naming the key (issue 20: "1,5" was read as 1),
    // not a silent fallback.
    rec.metadata.front().second = "garbage";
    EXPECT_THROW(sma::measurementVarianceOfRecording(rec, 0.0025), std::invalid_argument);
}

TEST(RecordingParams, SystemIsTheRecordedOneElseSpringAndABadValueNamesTheFile) {
    sma::Recording rec;
    rec.source = "r.csv";
    EXPECT_EQ(sma::systemOfRecording(rec), sma::SystemKind::Spring);
    rec.metadata.emplace_back("system", "beam");
    EXPECT_EQ(sma::systemOfRecording(rec), sma::SystemKind::Beam);
    rec.metadata.front().second = "pendulum";
    try {
        sma::systemOfRecording(rec);
        FAIL() << "expected an error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("r.csv"), std::string::npos) << e.what();
    }
}

// Columns renamed so that the unit is the name's last part (issue 24) open under their new names.
TEST(RecordingReader, OldColumnNamesReadUnderTheirNewOnes) {
    using namespace sma;
    const Recording rec = readRecordingFromString(
        "t_s,nis,P_T,P_sigma,dTtr_C_est,Rs_ohm_sd,alpha1_est,h_scale_est\n0,1,2,3,4,5,6,7\n", "old.csv");
    EXPECT_EQ(rec.columns, (std::vector<std::string>{"t_s", "nis_1", "P_T_C2", "P_sigma_MPa2", "dTtr_est_C", "Rs_sd_ohm",
                                                     "alpha1_est_per_C", "h_scale_est"}));
    EXPECT_EQ((*rec.column("P_sigma_MPa2"))[0], 3.0);
    // A file with both spellings keeps both (nothing is merged or lost).
    const Recording both = readRecordingFromString("t_s,nis,nis_1\n0,1,2\n", "both.csv");
    EXPECT_EQ(both.columns, (std::vector<std::string>{"t_s", "nis", "nis_1"}));
    EXPECT_EQ(parameterColumn("dTtr_C", "est"), "dTtr_est_C");
    EXPECT_EQ(parameterColumn("Rs_ohm", "sd"), "Rs_sd_ohm");
    EXPECT_EQ(parameterColumn("alpha1", "sd"), "alpha1_sd_per_C");
    EXPECT_EQ(parameterColumn("dsigma0_MPa", "est"), "dsigma0_est_MPa");
    EXPECT_EQ(parameterColumn("p_Ks_free", "est"), "p_Ks_free_est");
}
