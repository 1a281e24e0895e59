#pragma once
// Runs the chosen estimator on its own thread, fed by the rig's sample blocks through
// queued calls, and records each sample with its estimate (SessionRecorder). The GUI
// thread never waits for it: estimates come back as shared EstimateBlocks by a queued
// signal. Sample numbers are checked, so a sample lost between the device and the filter
// is counted, never silent.
#include <QObject>
#include <QString>
#include <QTimer>

#include <cmath>
#include <cstdint>
#include <memory>

#include "app/session/estimate_block.h"
#include "app/session/session_recorder.h"
#include "devices/common/sample_blocks.h"
#include "estimators/estimator.h"
#include "estimators/model_adequacy_monitor.h"

namespace sma::app {

class OnboardEstimator;

class FilterWorker : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;

    // All of these run in the worker's thread (call them through queued invocations).
    // monitor (may be null): says when the model does not fit the wire; each warning goes into the
    // recording as an event and out as modelWarning.
    void begin(std::shared_ptr<est::Estimator> estimator, std::shared_ptr<SessionRecorder> recorder,
               std::shared_ptr<est::ModelAdequacyMonitor> monitor = nullptr);
    void process(const dev::RigBlockPtr& block);
    void addEvent(double t_s, const QString& text);
    // Stream over: the closing 0 V row if needed, then close (fsync). Emits recordingClosed.
    void finish(const QString& reason);

    std::uint64_t steps() const { return steps_; }

signals:
    void estimates(sma::app::EstimateBlockPtr block);
    void recordingClosed(QString path, qint64 rows, QString error);
    void recordingError(QString error); // the disk failed mid-run; the run must stop
    void modelWarning(double t_s, QString text);  // the model does not fit (model_adequacy_monitor.h)

private:
    std::shared_ptr<est::Estimator> est_;
    OnboardEstimator* onboard_ = nullptr;  // est_ when it is --filter onboard
    std::shared_ptr<SessionRecorder> rec_;
    std::shared_ptr<est::ModelAdequacyMonitor> monitor_;
    QTimer* flushTimer_ = nullptr;
    std::uint64_t steps_ = 0, gaps_ = 0;
    std::uint64_t lastSeq_ = 0;
    bool haveSeq_ = false;
    double lastT_ = -INFINITY;
    bool failed_ = false;
};

} // namespace sma::app
