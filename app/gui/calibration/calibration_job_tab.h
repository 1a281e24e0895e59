#pragma once
// The calibration tabs whose workflow runs long (q sweep, heat fit, wire fit, ANN training,
// controller tuning) share one life cycle, kept here so that each tab holds only its own form,
// job and result. Run reads the form (a bad value: its message is shown and nothing starts),
// clears the last result, starts the job on a CalibrationRunner (calibration_runner.h) and says
// "starting…"; Cancel stops it ("cancelling…"); at the end the tab shows "cancelled", the
// workflow's error verbatim, or (the bar full) the result, and emits finished.
#include <QWidget>

#include <functional>

#include "app/gui/calibration/calibration_runner.h"

class QLabel;
class QProgressBar;
class QPushButton;
class QVBoxLayout;

namespace sma::gui {

class StatusMessage;

class CalibrationJobTab : public QWidget {
    Q_OBJECT
public:
    ~CalibrationJobTab() override;  // the runner cancels and joins

    bool run();  // starts the job; false (with the message) if it cannot
    void cancel();
    bool isRunning() const;
    int progressReports() const { return reports_; }  // of the current (or the last) job
    virtual QString resultText() const = 0;           // the summary of the result; empty without one
    StatusMessage* message() const { return msg_; }
    QProgressBar* progressBar() const { return progress_; }

signals:
    // cancelled: stopped by Cancel; error: the workflow's message (empty on success).
    void finished(bool cancelled, const QString& error);

protected:
    // What run() starts: work on the worker thread (it stores its result, e.g. into a shared_ptr
    // it captured); showResult on the GUI thread once work has returned; startedText: the
    // message while it runs.
    struct Job {
        CalibrationRunner::Job work;
        std::function<void()> showResult;
        QString startedText;
    };

    // cancelledText: the message after the user cancelled.
    CalibrationJobTab(const QString& cancelledText, QWidget* parent);

    // Creates the Run button (runText), Cancel, the progress bar, with withStage the grey line
    // that says where the job is, and the result summary (summaryLines tall), in this order: the
    // tab calls it where they stand in its creation order (the Tab key follows that order).
    void makeRunControls(const QString& runText, bool withStage, int summaryLines);
    void addRunControls(QVBoxLayout* column) const;  // Run and Cancel side by side, the bar, the stage line
    void setResultAction(QPushButton* b);            // Apply / Save / Use: disabled while there is no result
    // Before the tab opens another input: refused while a job runs (the message: refusal), else
    // the summary, the stage line, the result action and the bar are cleared.
    bool readyForNewInput(const QString& refusal);

    // The job from the form; throws (the message names what is wrong) before changing anything.
    virtual Job prepare() = 0;
    // Just before the job starts: drops the last result and clears (or sets up live) its plots.
    virtual void clearResult() = 0;
    virtual void onProgress(const cal::CalibrationProgress&) {}
    virtual void onCancelled() {}

    QLabel* stage_ = nullptr;  // null without the stage line
    QLabel* summary_ = nullptr;
    StatusMessage* msg_ = nullptr;  // the tab creates it, where it stands in its column

private:
    void onFinished(bool cancelled, const QString& error);

    QPushButton *run_ = nullptr, *cancel_ = nullptr, *action_ = nullptr;
    QProgressBar* progress_ = nullptr;
    CalibrationRunner* runner_;
    QString cancelledText_;
    std::function<void()> showResult_;  // the running job's
    int reports_ = 0;
};

} // namespace sma::gui
