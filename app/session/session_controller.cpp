#include "app/session/session_controller.h"

#include "app/session/onboard_estimator.h"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>

#include <cmath>
#include <sstream>

#include "app/session/filter_worker.h"
#include "app/session/rig_builder.h"
#include "app/session/session_recorder.h"
#include "app_version.h"
#include "io/recording_format.h"

namespace sma::app {

namespace {
constexpr int kDrainTimeout_ms = 1500;

std::string filterLabel(const FilterChoice& f) { return filterDescription(f.name, f.settings.q, f.settings.r); }

// A fresh folder <dir>/<yyyy-MM-dd_HHmmss>[_n].
QString makeSessionFolder(const QString& dir) {
    const QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyy-MM-dd_HHmmss"));
    QDir base(dir);
    QString name = stamp;
    for (int n = 2; base.exists(name); ++n) name = QStringLiteral("%1_%2").arg(stamp).arg(n);
    if (!base.mkpath(name)) throw std::runtime_error(dir.toStdString() + ": cannot create the session folder " + name.toStdString());
    return QFileInfo(base.filePath(name)).absoluteFilePath();
}
} // namespace

const char* toString(SessionState s) {
    switch (s) {
    case SessionState::Idle: return "idle";
    case SessionState::Starting: return "starting";
    case SessionState::Running: return "running";
    case SessionState::Paused: return "paused";
    case SessionState::Stopping: return "stopping";
    case SessionState::Finished: return "finished";
    case SessionState::Faulted: return "faulted";
    }
    return "?";
}

SessionController::SessionController(QObject* parent) : QObject(parent), settings_(SessionSettings::defaults()) {
    registerSessionMetaTypes();
    qRegisterMetaType<SessionState>();
    thread_.setObjectName(QStringLiteral("filter"));
    worker_ = new FilterWorker;
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(worker_, &FilterWorker::estimates, this, &SessionController::onEstimates, Qt::QueuedConnection);
    connect(worker_, &FilterWorker::recordingClosed, this, &SessionController::onRecordingClosed, Qt::QueuedConnection);
    connect(worker_, &FilterWorker::modelWarning, this, [this](double t, const QString& text) {
        emit message(tr("warning: %1").arg(text));
        emit eventAdded(t, tr("model: %1").arg(text));
    }, Qt::QueuedConnection);
    connect(worker_, &FilterWorker::recordingError, this, [this](const QString& e) {
        emit message(tr("recording failed: %1").arg(e));
        if (isActive() && state_ != SessionState::Stopping) {
            faulted_ = true;
            beginStop(tr("recording failed: %1").arg(e));
        }
    }, Qt::QueuedConnection);
    thread_.start();
    drainTimer_.setSingleShot(true);
    connect(&drainTimer_, &QTimer::timeout, this, [this] {
        emit message(tr("the rig did not confirm 0 V within %1 s; stopping it anyway").arg(kDrainTimeout_ms / 1000.0));
        finishStop();
    });
    statsClock_.start();
}

SessionController::~SessionController() {
    if (rig_) rig_->stop(); // 0 V first, whatever state we are in
    if (isActive() && !finishing_) {
        finishing_ = true;
        accepting_ = false;
        const QString reason = QStringLiteral("application closed");
        FilterWorker* w = worker_;
        QMetaObject::invokeMethod(w, [w, reason] { w->finish(reason); }, Qt::BlockingQueuedConnection);
    } else if (finishing_) {
        // The worker is closing the file now; wait for it (the queued close is in its queue).
        FilterWorker* w = worker_;
        QMetaObject::invokeMethod(w, [] {}, Qt::BlockingQueuedConnection);
    }
    heartbeat_.reset();
    thread_.quit();
    thread_.wait();
    rig_.reset();
}

bool SessionController::isActive() const {
    return state_ == SessionState::Starting || state_ == SessionState::Running || state_ == SessionState::Paused ||
           state_ == SessionState::Stopping;
}

double SessionController::duration_s() const {
    if (replay_) return NAN; // the recording decides; progress is its time
    if (settings_.control.enabled) return settings_.control.setpoint.duration_s();
    return settings_.waveform.duration_s();
}

QStringList SessionController::configure(const SessionSettings& s) {
    QStringList out;
    if (isActive()) out << tr("a run is in progress: stop it first");
    for (const auto& p : s.problems()) out << QString::fromStdString(p);
    if (out.isEmpty()) settings_ = s;
    return out;
}

void SessionController::setState(SessionState s) {
    if (s == state_) return;
    state_ = s;
    emit stateChanged(s);
}

void SessionController::fail(const QString& reason) {
    emit message(reason);
    setState(SessionState::Faulted);
    emit finished(false, reason);
}

void SessionController::start() {
    if (isActive()) return;
    const auto problems = settings_.problems();
    if (!problems.empty()) {
        QStringList l;
        for (const auto& p : problems) l << QString::fromStdString(p);
        fail(tr("cannot start: %1").arg(l.join(QStringLiteral("; "))));
        return;
    }
    teardownRig();
    BuiltRig built;
    std::shared_ptr<est::Estimator> estimator;
    std::shared_ptr<SessionRecorder> recorder;
    try {
        SimulatedPlant plant;
        plant.system = settings_.system;
        plant.params = settings_.params;  // edited or not: the plant is the filter's wire
        RigChoice rigChoice = settings_.rig;
        rigChoice.onboardEstimate = settings_.filter.name == kOnboardFilter;  // the board must run it
        built = buildRig(rigChoice, plant);
        if (settings_.filter.name == kOnboardFilter)
            estimator = std::make_shared<OnboardEstimator>(settings_.params, settings_.system);
        else
            estimator = est::makeEstimator(settings_.filter.name, settings_.params, settings_.system, settings_.filter.settings);
        parameterNames_ = estimator->parameterNames();
    } catch (const std::exception& e) {
        fail(tr("cannot start: %1").arg(QString::fromStdString(e.what())));
        return;
    }
    rig_ = std::move(built.rig);
    replay_ = built.replay;
    rigMaxV_ = built.maxVoltage_V;
    rigSenseV_ = built.senseVoltage_V;
    rigSimulated_ = built.simulated;
    rigConfigJson_ = built.configJson;
    rigName_ = built.configName;
    if (const QString e = prepareControl(built); !e.isEmpty()) {
        rig_.reset();
        fail(tr("cannot start: %1").arg(e));
        return;
    }
    try {
        choosePaths();
        const RecordingMetadata md = recordingMetadata();
        // The simulated rig's truth, or a replayed simulation's (its truth columns are replayed).
        const bool truth = (settings_.rig.recordTruth && rigSimulated_) || built.replayTruth;
        recorder = std::make_shared<SessionRecorder>(csvPath_.toStdString(), md, truth, bool(control_));
        writeSessionJson(QStringLiteral("running"), QString(), 0);
    } catch (const std::exception& e) {
        rig_.reset();
        fail(tr("cannot record: %1").arg(QString::fromStdString(e.what())));
        return;
    }

    FilterWorker* w = worker_;
    // The model-adequacy monitor runs next to the filter, on its thread (estimators that learn
    // nothing have nothing for its drift rule, but their innovations are still watched).
    std::shared_ptr<est::ModelAdequacyMonitor> monitor;
    if (estimator) monitor = std::make_shared<est::ModelAdequacyMonitor>(settings_.params, estimator->parameterNames());
    QMetaObject::invokeMethod(w, [w, estimator, recorder, monitor] { w->begin(estimator, recorder, monitor); },
                              Qt::QueuedConnection);

    dev::LiveRig* r = rig_.get();
    connectRig(r);
    resetRunState();
    setState(SessionState::Starting);
    emit recordingStarted(csvPath_);
    emit message(tr("connecting to %1…").arg(r->description()));
    r->start();
}

// The control loop of a control run (none otherwise): the set's steady-state inverse inside the
// rig's limits, the set-point checked against its stroke. Returns the problem, if any.
QString SessionController::prepareControl(const BuiltRig& built) {
    control_.reset();
    if (!settings_.control.enabled) return {};
    try {
        ControlRange range;
        if (std::isfinite(built.maxVoltage_V)) range.maxVoltage_V = built.maxVoltage_V;
        if (std::isfinite(built.R0_ohm)) range.R0_ohm = built.R0_ohm;
        if (std::isfinite(built.maxCurrent_A)) range.maxCurrent_A = built.maxCurrent_A;
        if (std::isfinite(built.maxWireTemperature_C)) range.maxWireTemperature_C = built.maxWireTemperature_C;
        const auto map = controlMap(settings_.params, settings_.system, range);
        control_ = makeControlLoop(settings_.control, settings_.params, settings_.system, settings_.filter.settings, map);
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

double SessionController::expectedProgramVoltage(const dev::RigSample& last) const {
    if (control_) return std::isfinite(last.u_ctrl_V) ? last.u_ctrl_V : 0.0;
    return settings_.waveform.voltage(waveT_);
}

// Where the run is recorded: --out's file (and <out>.session.json beside it), else a new folder
// of its own under the session directory.
void SessionController::choosePaths() {
    if (!settings_.outPath.empty()) {
        csvPath_ = QFileInfo(QString::fromStdString(settings_.outPath)).absoluteFilePath();
        folder_ = QFileInfo(csvPath_).absolutePath();
        QDir().mkpath(folder_);
        QString base = csvPath_;
        if (base.endsWith(QStringLiteral(".csv"), Qt::CaseInsensitive)) base.chop(4);
        jsonPath_ = base + QStringLiteral(".session.json");
    } else {
        folder_ = makeSessionFolder(QString::fromStdString(settings_.sessionDir));
        csvPath_ = QDir(folder_).filePath(QStringLiteral("run.csv"));
        jsonPath_ = QDir(folder_).filePath(QStringLiteral("session.json"));
    }
}

// The recording's header: what was run, on which rig, with which set, waveform and filter.
RecordingMetadata SessionController::recordingMetadata() const {
    RecordingInfo info;
    info.appVersion = SMA_APP_VERSION;
    // An edited set is not what its name loads: the name then points nowhere and readers
    // (smasense-cli estimate) use the full set in params_json.
    info.params = settings_.paramsEdited() ? settings_.params.name + " (edited)" : settings_.paramsSpec;
    info.system = sma::toString(settings_.system);
    info.waveform = replay_ ? "replay of " + settings_.rig.replayFile : settings_.waveform.name();
    info.filter = filterLabel(settings_.filter);
    info.device = rig_->description().toStdString();
    RecordingMetadata md = makeRecordingMetadata(info);
    md.emplace_back("params_json", json::dump(settings_.params.toJson(), -1));
    if (!replay_) md.emplace_back("waveform_json", json::dump(settings_.waveform.toJson(), -1));
    if (control_) md.emplace_back("control_json", json::dump(settings_.control.toJson(), -1));
    md.emplace_back("noise_R_ohm", formatMetadataNumber(std::sqrt(settings_.filter.settings.r)));
    md.emplace_back("rig", rigName_);
    // A simulated wire set off the model: the recording says so (the laser shows the truth).
    if (settings_.rig.kind == RigChoice::Kind::Simulated && !isNoDeviation(settings_.rig.plantDeviation))
        md.emplace_back("simulated_wire", describeDeviation(settings_.rig.plantDeviation));
    md.emplace_back("session_json", QFileInfo(jsonPath_).fileName().toStdString());
    return md;
}

// The rig's signals: samples, faults, the stop, notices and limits (as events, the latter at most
// one per reason and 5 s).
void SessionController::connectRig(dev::LiveRig* r) {
    connect(r, &dev::LiveRig::started, this, &SessionController::onRigStarted);
    connect(r, &dev::LiveRig::samples, this, &SessionController::onRigSamples);
    connect(r, &dev::LiveRig::fault, this, &SessionController::onRigFault);
    connect(r, &dev::LiveRig::stopped, this, &SessionController::onRigStopped);
    connect(r, &dev::LiveRig::notice, this, [this](const QString& text) {
        addEvent(tr("notice: %1").arg(text));
        emit message(text);
    });
    connect(r, &dev::LiveRig::limitApplied, this, [this](double req, double applied, const QString& reason) {
        if (replay_) return;
        stats_.limited = std::isfinite(applied) && applied < req;
        if (reason != lastLimitReason_ || rigT_ - lastLimitEvent_t_ > 5.0) {
            lastLimitReason_ = reason;
            lastLimitEvent_t_ = rigT_;
            addEvent(tr("limit: %1 V requested, %2 V applied (%3)").arg(req, 0, 'f', 2).arg(applied, 0, 'f', 2).arg(reason));
        }
    });
}

// A fresh run's counters, flags and clocks.
void SessionController::resetRunState() {
    stats_ = SessionStats{};
    stats_.parameterNames = parameterNames_;
    nis_.reset();
    lastFault_.reset();
    accepting_ = true;
    finishing_ = estopped_ = faulted_ = false;
    stopReason_.clear();
    rigT_ = waveT_ = 0.0;
    requested_V_ = 0.0;
    mismatchSince_ = rateT0_ = NAN;
    rateN_ = 0;
    lastLimitReason_.clear();
    lastLimitEvent_t_ = -1e9;
}

void SessionController::onRigStarted() {
    if (state_ != SessionState::Starting) return;
    setState(SessionState::Running);
    addEvent(tr("start: %1").arg(rig_->description()));
    emit message(tr("running on %1").arg(rig_->description()));
    if (replay_) return;
    // The rig plays the waveform on the device clock; this thread only follows it (progress,
    // the end, and what the samples should show).
    expectVoltage(control_ ? 0.0 : settings_.waveform.voltage(0.0));
    // Before the rig has measured R, a waveform across the wire is delivered with the set's R at
    // its initial state (ambient, martensite).
    double R0set = NAN;
    try {
        const SmaModel model(settings_.params, settings_.system);
        R0set = model.measuredResistance(model.initialState());
    } catch (const std::exception&) {
        // an invalid set never gets here (start() validated it); the rig then assumes its minimum R
    }
    if (control_) {
        // The loop runs in the rig's I/O thread from here on, where the samples arrive.
        addEvent(tr("control: displacement, set-point %1, feedback %2")
                     .arg(QString::fromStdString(settings_.control.setpoint.name()),
                          QString::fromStdString(settings_.control.feedback)));
        // The worker thread's beat tells the rig's host-stall guard that the host is alive
        // while this (GUI) thread is late: the loop does not wait for it.
        heartbeat_ = std::make_unique<dev::HostHeartbeat>(&thread_);
        rig_->watchHostBeat(heartbeat_->beat());
        rig_->playControl(control_, R0set);
        return;
    }
    rig_->playProgram(settings_.waveform, R0set);
}

void SessionController::expectVoltage(double V) {
    requested_V_ = V;
    stats_.requested_V = V;
}

void SessionController::onRigSamples(const dev::RigBlockPtr& block) {
    if (!accepting_ || !block || block->samples.empty()) return;
    const dev::RigSample& last = block->samples.back();
    rigT_ = last.t_s;
    if (replay_) {
        waveT_ = rigT_;
    } else if (state_ == SessionState::Running && std::isfinite(last.program_t_s)) {
        // The rig's program time; while paused the session shows where it paused (blocks
        // already under way when the hold reached the rig may still add a few ms there).
        waveT_ = last.program_t_s;
    }

    stats_.samples += block->samples.size();
    stats_.framesMissed = block->link.framesMissed;
    stats_.crcErrors = block->link.crcErrors;
    stats_.malformed = block->link.malformed;
    if (std::isnan(rateT0_)) {
        rateT0_ = block->samples.front().t_s;
        rateN_ = 0;
    }
    rateN_ += block->samples.size();
    if (last.t_s - rateT0_ >= 1.0) {
        stats_.deviceRate_Hz = double(rateN_ - 1) / (last.t_s - rateT0_);
        rateT0_ = last.t_s;
        rateN_ = 1;
    }
    stats_.applied_V = last.V_cmd_V;
    stats_.measuredVT_V = last.V_T_V;
    stats_.rigTemperature_C = last.T_est_C;
    if (!replay_ && (state_ == SessionState::Running || state_ == SessionState::Paused)) {
        // The confirmed state must follow the request (unless a limit clamped it).
        // A waveform across the wire is checked across the wire (the rig scales its command by
        // (R + R0)/R, which moves with R); across wire + R0 against the command itself.
        const bool acrossWire = control_ || settings_.waveform.across() == Waveform::Across::Wire;
        // At the rig's sensing floor the command is the floor, whatever the waveform asks below it.
        const bool atSenseFloor = rigSenseV_ > 0 && std::abs(last.V_cmd_V - rigSenseV_) < 0.05;
        const bool off = !stats_.limited && !atSenseFloor &&
                         (acrossWire ? std::isfinite(last.V_sma_V) &&
                                           std::abs(last.V_sma_V - requested_V_) > std::max(0.1, 0.05 * requested_V_)
                                     : std::abs(last.V_cmd_V - requested_V_) > std::max(0.05, 0.03 * requested_V_));
        const bool meas = std::isfinite(last.V_T_V) && std::abs(last.V_T_V - last.V_cmd_V) > 0.3 + 0.1 * last.V_cmd_V;
        if (off || meas) {
            if (std::isnan(mismatchSince_)) mismatchSince_ = last.t_s;
        } else {
            mismatchSince_ = NAN;
        }
        stats_.mismatch = std::isfinite(mismatchSince_) && last.t_s - mismatchSince_ > 0.5;
    }

    FilterWorker* w = worker_;
    QMetaObject::invokeMethod(w, [w, block] { w->process(block); }, Qt::QueuedConnection);
    emit measured(block);

    if (state_ == SessionState::Running && !replay_) {
        if (waveT_ >= duration_s()) beginStop(control_ ? tr("set-point complete") : tr("waveform complete"));
        else expectVoltage(expectedProgramVoltage(last));
    } else if (state_ == SessionState::Stopping && !finishing_ && last.V_cmd_V == 0.0) {
        finishStop(); // the rig confirmed 0 V: this block is the last one recorded
    }
    emit progress(waveT_, duration_s());
}

void SessionController::onEstimates(const EstimateBlockPtr& block) {
    if (!block) return;
    stats_.filtered = block->steps;
    stats_.seqGaps = block->seqGaps;
    if (!block->estimates.empty())
        stats_.us_per_step = stats_.us_per_step > 0 ? 0.9 * stats_.us_per_step + 0.1 * block->us_per_step
                                                    : block->us_per_step;
    for (std::size_t i = 0; i < block->estimates.size(); ++i)
        if (std::isfinite(block->samples[i].R_meas_ohm)) nis_.add(block->estimates[i].nis);
    stats_.nisMean = nis_.mean();
    stats_.nis = nis_.health();
    stats_.rows = block->steps;
    if (!block->estimates.empty()) {
        const est::Estimate& e = block->estimates.back();
        stats_.parameters = e.params;
        stats_.parameterSds = e.paramsSd;
        // The interlock acts on the higher of the rig's own estimate and the filter's T + 2σ.
        if (rig_ && !replay_ && std::isfinite(e.T_C) && std::isfinite(e.P_T) && e.P_T >= 0)
            rig_->reportFilterTemperature(e.T_C + 2.0 * std::sqrt(e.P_T));
    }
    emit estimated(block);
    if (statsClock_.elapsed() > 200) {
        statsClock_.restart();
        emit statsChanged();
    }
}

void SessionController::onRigFault(const dev::DeviceFault& f) {
    if (quietEstop_) return;
    lastFault_ = f;
    if (accepting_) {
        const QString text = tr("fault: %1").arg(f.describe());
        FilterWorker* w = worker_;
        const double t = rigT_;
        QMetaObject::invokeMethod(w, [w, t, text] { w->addEvent(t, text); }, Qt::QueuedConnection);
        emit eventAdded(t, text);
    }
    emit deviceFault(f);
    if (estopped_) return; // our own E-STOP, reported by the rig
    if (!f.fatal) {
        emit message(f.describe());
        return;
    }
    if (!isActive() || finishing_) return;
    faulted_ = true;
    stopReason_ = tr("device fault: %1").arg(f.describe());
    emit message(stopReason_);
    setState(SessionState::Stopping);
    finishStop();
}

void SessionController::onRigStopped() {
    if (!isActive() || finishing_ || estopped_) return;
    // The rig ended the stream by itself: the replay reached its end, or a device gave up.
    stopReason_ = replay_ ? tr("replay complete") : tr("the rig stopped");
    setState(SessionState::Stopping);
    finishStop();
}

void SessionController::pause() {
    if (state_ != SessionState::Running || replay_) return;
    expectVoltage(0.0);
    rig_->holdProgram(true);
    setState(SessionState::Paused);
    addEvent(tr("pause (heating at 0 V)"));
}

void SessionController::resume() {
    if (state_ != SessionState::Paused) return;
    setState(SessionState::Running);
    addEvent(tr("resume"));
    expectVoltage(control_ ? 0.0 : settings_.waveform.voltage(waveT_));
    rig_->holdProgram(false);
}

void SessionController::stop() { beginStop(tr("operator stop")); }

void SessionController::beginStop(const QString& reason) {
    const SessionState was = state_;
    if (was != SessionState::Starting && was != SessionState::Running && was != SessionState::Paused) return;
    stopReason_ = reason;
    setState(SessionState::Stopping);
    if (replay_ || was == SessionState::Starting || !rig_) {
        finishStop();
        return;
    }
    expectVoltage(0.0);
    rig_->setDriveVoltage(0.0); // first; ends the rig's program
    drainTimer_.start(kDrainTimeout_ms);
}

void SessionController::finishStop() {
    if (finishing_) return;
    finishing_ = true;
    drainTimer_.stop();
    accepting_ = false;
    if (rig_) rig_->stop(); // sets 0 V before it stops the stream
    const QString reason = stopReason_;
    FilterWorker* w = worker_;
    QMetaObject::invokeMethod(w, [w, reason] { w->finish(reason); }, Qt::QueuedConnection);
}

void SessionController::emergencyStop() {
    if (rig_) {
        estopped_ = isActive();
        // An idle or finished rig is zeroed all the same, but there is no run to stop: its
        // "emergency stop" report is not logged, shown or recorded.
        quietEstop_ = !isActive();
        rig_->emergencyStop(); // every output path to 0 V at once, before anything else
        quietEstop_ = false;
    }
    if (!isActive() || finishing_) return;
    emit message(tr("EMERGENCY STOP: heating output set to 0 V"));
    const QString text = tr("E-STOP");
    FilterWorker* w = worker_;
    const double t = rigT_;
    QMetaObject::invokeMethod(w, [w, t, text] { w->addEvent(t, text); }, Qt::QueuedConnection);
    emit eventAdded(t, text);
    stopReason_ = tr("emergency stop");
    setState(SessionState::Stopping);
    finishStop();
}

void SessionController::addEvent(const QString& text) {
    if (!accepting_) return;
    FilterWorker* w = worker_;
    const double t = rigT_;
    QMetaObject::invokeMethod(w, [w, t, text] { w->addEvent(t, text); }, Qt::QueuedConnection);
    emit eventAdded(t, text);
}

void SessionController::onRecordingClosed(const QString& path, qint64 rows, const QString& error) {
    if (!finishing_) return;
    stats_.rows = std::uint64_t(rows);
    QString reason = stopReason_;
    if (!error.isEmpty()) {
        reason += tr("; closing the recording failed: %1").arg(error);
        faulted_ = true;
    }
    const QString status = estopped_ ? QStringLiteral("emergency-stop")
                           : faulted_ ? QStringLiteral("faulted")
                                      : QStringLiteral("finished");
    try {
        writeSessionJson(status, reason, rows);
    } catch (const std::exception& e) {
        emit message(tr("cannot update %1: %2").arg(jsonPath_, QString::fromStdString(e.what())));
    }
    finishing_ = false;
    setState(faulted_ ? SessionState::Faulted : SessionState::Finished);
    emit statsChanged();
    emit recordingClosed(path, rows);
    emit message(tr("%1: %2 rows in %3").arg(reason).arg(rows).arg(path));
    emit finished(!faulted_ && !estopped_, reason);
}

void SessionController::writeSessionJson(const QString& status, const QString& reason, qint64 rows) {
    json::Value j;
    j.set("format", "smasense-session");
    j.set("format_version", 1);
    j.set("app_version", SMA_APP_VERSION);
    j.set("recording", QFileInfo(csvPath_).fileName().toStdString());
    j.set("status", status.toStdString());
    if (!reason.isEmpty()) j.set("end_reason", reason.toStdString());
    j.set("rows", double(rows));
    j.set("written_utc", formatUtcTimestamp(std::chrono::system_clock::now()));
    if (rig_) j.set("device", rig_->description().toStdString());
    j.set("settings", settings_.toJson());
    if (!rigConfigJson_.isNull()) j.set("rig_config", rigConfigJson_);
    if (lastFault_) {
        json::Value f;
        f.set("device", lastFault_->device.toStdString());
        f.set("port", lastFault_->port.toStdString());
        f.set("message", lastFault_->message.toStdString());
        f.set("t_s", lastFault_->t_s);
        j.set("fault", f);
    }
    json::writeFile(jsonPath_.toStdString(), j);
}

void SessionController::teardownRig() {
    heartbeat_.reset();
    if (!rig_) return;
    rig_->disconnect(this);
    rig_->stop();
    rig_.reset();
}

} // namespace sma::app
