#pragma once
// Replay controls of a recording shown in the live views: play/pause (Space), step one
// sample (→), speed ×0.1…×100, seek, loop a range, export the range.
#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;

namespace sma::app {
class RecordingPlayer;
}

namespace sma::gui {

class ReplayPanel : public QWidget {
    Q_OBJECT
public:
    ReplayPanel(app::RecordingPlayer* player, QWidget* parent = nullptr);
    QPushButton* playButton() const { return play_; }

signals:
    void message(QString text);

private:
    void onOpened();
    void onPosition(double t);
    void applyLoop();
    void exportRange();

    app::RecordingPlayer* player_;
    QLabel* file_;
    QPushButton *play_, *step_, *export_;
    QComboBox* speed_;
    QSlider* seek_;
    QLabel* pos_;
    QCheckBox* loop_;
    QDoubleSpinBox *loopStart_, *loopEnd_;
    bool seeking_ = false;
};

} // namespace sma::gui
