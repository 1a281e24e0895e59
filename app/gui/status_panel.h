#pragma once
// The status bar: device sample rate, lost samples, filter cost per step, NIS health, and
// where the run is recording with a button that opens the folder.
#include <QObject>
#include <QString>

#include "app/session/session_stats.h"

class QLabel;
class QPushButton;
class QStatusBar;

namespace sma::gui {

class StatusPanel : public QObject {
    Q_OBJECT
public:
    explicit StatusPanel(QStatusBar* bar);
    void showStats(const app::SessionStats& s);
    void showRecording(const QString& csvPath, bool open);
    QString recordingText() const;
    QString healthText() const;

private:
    QStatusBar* bar_;
    QLabel *rate_, *lost_, *cost_, *nis_, *rec_;
    QPushButton* openFolder_;
    QString folder_;
};

} // namespace sma::gui
