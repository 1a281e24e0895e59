#pragma once
// Owns one run: builds the rig, opens the session folder (run.csv in the core recording
// format + session.json with the parameter set, waveform, filter and rig settings), has the
// rig play the waveform on its own clock (LiveRig::playProgram) and follows its program
// time, feeds the rig's sample blocks to the FilterWorker on its own
// thread and hands measured and estimated blocks to whoever draws them. Used by the GUI
// and by `smasense-cli run`, so both behave the same.
//
// Safety: every stop path sets the heating output to 0 V first. stop() and the end of the
// waveform command 0 V, wait (at most 1.5 s) until the rig reports a sample at 0 V, then
// stop the rig; emergencyStop() zeroes every output path at once and stops the rig; a fatal
// device fault stops the rig (which has zeroed the other device already). If the stream
// ended with a non-zero command the recording gets a closing 0 V row. Pause holds the
// rig's program at 0 V while the stream and the recording go on.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QThread>
#include <QTimer>

#include <memory>
#include <optional>

#include "app/session/estimate_block.h"
#include "app/session/nis_monitor.h"
#include "app/session/rig_builder.h"
#include "app/session/session_settings.h"
#include "app/session/session_stats.h"
#include "devices/common/device_fault.h"
#include "devices/rig/live_rig.h"
#include "io/recording_format.h"

namespace sma::app {

class FilterWorker;

enum class SessionState { Idle, Starting, Running, Paused, Stopping, Finished, Faulted };
const char* toString(SessionState s);

class SessionController : public QObject {
    Q_OBJECT
public:
    explicit SessionController(QObject* parent = nullptr);
    ~SessionController() override; // a live run is stopped (0 V first) and its recording closed

    // Takes the settings for the next start(); returns every problem (empty: accepted).
    QStringList configure(const SessionSettings& s);
    const SessionSettings& settings() const { return settings_; }
    SessionState state() const { return state_; }
    bool isActive() const; // Starting, Running, Paused or Stopping

    QString sessionFolder() const { return folder_; }
    QString recordingPath() const { return csvPath_; }
    QString sessionJsonPath() const { return jsonPath_; }
    double waveformTime_s() const { return waveT_; }
    double duration_s() const;
    const SessionStats& stats() const { return stats_; }
    dev::LiveRig* rig() const { return rig_.get(); }
    double rigMaxVoltage_V() const { return rigMaxV_; }
    std::optional<dev::DeviceFault> lastFault() const { return lastFault_; }

public slots:
    void start();
    void pause();
    void resume();
    void stop();
    void emergencyStop();
    void addEvent(const QString& text); // at the current rig time; stored in the recording

signals:
    void stateChanged(sma::app::SessionState state);
    void measured(sma::dev::RigBlockPtr block);
    void estimated(sma::app::EstimateBlockPtr block);
    void progress(double t_s, double duration_s);
    void eventAdded(double t_s, QString text);
    void message(QString text);
    void deviceFault(sma::dev::DeviceFault fault);
    void recordingStarted(QString csvPath);
    void recordingClosed(QString csvPath, qint64 rows);
    void finished(bool ok, QString reason);
    void statsChanged();

private:
    void setState(SessionState s);
    void onRigStarted();
    void onRigSamples(const dev::RigBlockPtr& block);
    void onRigFault(const dev::DeviceFault& f);
    void onRigStopped();
    void onEstimates(const EstimateBlockPtr& block);
    void onRecordingClosed(const QString& path, qint64 rows, const QString& error);
    // What the rig should now be applying (for the status and the mismatch check).
    void expectVoltage(double V);
    void beginStop(const QString& reason);
    void finishStop();
    void fail(const QString& reason);
    void writeSessionJson(const QString& status, const QString& reason, qint64 rows);
    void choosePaths();
    RecordingMetadata recordingMetadata() const;
    void connectRig(dev::LiveRig* r);
    void resetRunState();
    void teardownRig();
    double rigTime() const { return rigT_; }
    // Closed-loop control (issue 23): the loop for the rig, and what the rig should now apply
    // across the wire (the loop's voltage at the last sample, or the waveform's).
    QString prepareControl(const BuiltRig& built);
    double expectedProgramVoltage(const dev::RigSample& last) const;

    SessionSettings settings_;
    SessionState state_ = SessionState::Idle;
    std::unique_ptr<dev::LiveRig> rig_;
    bool replay_ = false;
    double rigMaxV_ = NAN;
    double rigSenseV_ = 0;
    bool rigSimulated_ = false;  // the rig's DAQ is the simulation: its samples carry the truth  // the rig's sensing floor (drive.sense_voltage_V): a command at it is expected
    json::Value rigConfigJson_;
    std::string rigName_;
    QThread thread_;
    FilterWorker* worker_ = nullptr;
    bool accepting_ = false;   // rig blocks still go to the worker
    bool finishing_ = false;   // finish() was posted to the worker
    bool estopped_ = false;
    bool quietEstop_ = false; // emergencyStop() on an idle rig: its report is not a run's event
    bool faulted_ = false;
    QString stopReason_;
    QString folder_, csvPath_, jsonPath_;
    QTimer drainTimer_;
    double rigT_ = 0.0;
    double waveT_ = 0.0;
    double requested_V_ = 0.0;
    double mismatchSince_ = NAN;
    double rateT0_ = NAN;
    std::uint64_t rateN_ = 0;
    QString lastLimitReason_;
    double lastLimitEvent_t_ = -1e9;
    SessionStats stats_;
    std::vector<std::string> parameterNames_;  // of the running estimator
    NisMonitor nis_;
    std::shared_ptr<ctrl::ClosedLoop> control_;  // the run's loop, handed to the rig (null: a waveform run)
    std::unique_ptr<dev::HostHeartbeat> heartbeat_;  // under control: the worker thread's beat for the rig's guard
    std::optional<dev::DeviceFault> lastFault_;
    QElapsedTimer statsClock_;
};

} // namespace sma::app

Q_DECLARE_METATYPE(sma::app::SessionState)
