#pragma once
// Run controls, always on top: a red E-STOP that is always enabled and always visible (first,
// so a narrow window never folds it away; Esc while a run is live and the main window is
// active), Start, Pause/Resume, Stop, the progress over the waveform's duration and an event
// note (Ctrl+M or Enter drops it into the recording).
#include <QToolBar>

#include "app/session/session_controller.h"

class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QAction;

namespace sma::gui {

class RunToolbar : public QToolBar {
    Q_OBJECT
public:
    explicit RunToolbar(QWidget* parent = nullptr);
    QAction* startAction() const { return start_; }
    QAction* pauseAction() const { return pause_; }
    QAction* stopAction() const { return stop_; }
    QAction* estopAction() const { return estop_; }
    QAction* markAction() const { return mark_; }
    QPushButton* estopButton() const { return estopButton_; }

public slots:
    void setState(sma::app::SessionState s);
    void setProgress(double t_s, double duration_s);

signals:
    void startRequested();
    void pauseRequested();
    void resumeRequested();
    void stopRequested();
    void emergencyStopRequested();
    void eventNote(QString text);

private:
    QAction *start_, *pause_, *stop_, *estop_, *mark_;
    QPushButton* estopButton_;
    QProgressBar* progress_;
    QLabel* time_;
    QLabel* state_;
    QLineEdit* note_;
    bool paused_ = false;
};

} // namespace sma::gui
