#pragma once
// Runs one long calibration (q sweep, heat fit) on a worker thread so the panel stays live. The
// core workflows take a CalibrationControl (calibration_control.h): its progress callback runs
// on the worker, so each report is posted to this object's (the GUI) thread as a queued call,
// and Cancel sets the atomic flag the workflow polls - it then throws CalibrationCancelled.
// A std::thread, not QtConcurrent (Qt6::Concurrent is not linked). The job stores its own
// result (e.g. into a shared_ptr it captured); `finished` comes after the thread has ended,
// so the result may be read from the slot without a lock.
#include <QObject>
#include <QPointer>
#include <QString>

#include <atomic>
#include <functional>
#include <thread>

#include "calibration/calibration_control.h"

class QPushButton;
class QProgressBar;

namespace sma::gui {

class CalibrationRunner : public QObject {
    Q_OBJECT
public:
    using Job = std::function<void(const cal::CalibrationControl&)>;

    explicit CalibrationRunner(QObject* parent = nullptr);
    ~CalibrationRunner() override;  // cancels a running job and waits for it

    bool start(Job job);  // false if one is running
    void cancel();
    bool isRunning() const { return running_; }
    // The tab's Run and Cancel buttons and progress bar (any may be null), kept in step with the
    // job by the runner: Run disabled and Cancel enabled while it runs, the bar from 0 to each
    // report's fraction (per mille). The tab fills the bar on a successful end.
    void bindControls(QPushButton* run, QPushButton* cancel, QProgressBar* bar);

signals:
    void progress(const sma::cal::CalibrationProgress& p);
    // cancelled: stopped by cancel(); error: the workflow's message (empty on success).
    void finished(bool cancelled, const QString& error);

private:
    void join();
    void showRunning(bool on);

    QPointer<QPushButton> run_, cancelButton_;
    QPointer<QProgressBar> bar_;

    std::thread thread_;
    std::atomic<bool> cancel_{false};
    bool running_ = false;
};

} // namespace sma::gui
