#pragma once
// Writes one run's recording: rows of measured channels + estimates (recording_columns.h)
// through core's crash-safe RecordingWriter (rows reach the file at least once a second,
// so a killed process loses at most the last second), event lines, and - whenever the
// stream ended with a non-zero command (E-STOP, a device fault) - a closing row showing
// the commanded 0 V. Lives in the filter worker's thread; never touched by the GUI thread
// after it was handed over.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "devices/common/sample_blocks.h"
#include "estimators/estimator.h"
#include "io/recording_writer.h"

namespace sma::app {

class SessionRecorder {
public:
    // Opens (creates) the file; throws std::runtime_error naming the path.
    // withTruth: the columns end with truthColumns(), filled from RigSample::truth.
    // withControl: then controlColumns() (delta_ref_mm, u_ctrl_V, ctrl_mode) from the RigSample.
    SessionRecorder(const std::string& path, const RecordingMetadata& metadata, bool withTruth = false,
                    bool withControl = false);

    // e == nullptr: no estimate (NaN columns); haveSeq false: NaN sample number.
    void append(const dev::RigSample& s, const est::Estimate* e, bool haveSeq = true);
    void event(double t_s, const std::string& text);
    // After the stream stopped: if the last row did not command 0 V, one more row at the
    // same time with V_cmd_V = V_T_V = V_sma_V = 0 (the output the stop set) and NaN for
    // everything that was not measured. Returns true if it wrote one.
    bool closeWithZeroRow();
    // A sample that could not be recorded (the disk is full): the closing lines are put at the
    // latest time the stream reached, not at the last row that made it to the file.
    void skipped(const dev::RigSample& s) { lastSeenT_ = std::max(lastSeenT_, s.t_s); }
    void flushIfDue() { writer_.flushIfDue(); }
    void close() { writer_.close(); }

    const std::string& path() const { return writer_.path(); }
    std::size_t rows() const { return writer_.rowsWritten(); }
    double lastTime_s() const { return std::max(lastT_, lastSeenT_); }
    double lastCommand_V() const { return lastVcmd_; }

private:
    RecordingWriter writer_;
    bool withTruth_;
    bool withControl_ = false;
    std::size_t controlAt_ = 0;  // the first control column: after the session's own (and the truth)
    std::vector<double> row_;
    double lastT_ = 0.0;
    double lastSeenT_ = 0.0;
    double lastVcmd_ = 0.0;
};

} // namespace sma::app
