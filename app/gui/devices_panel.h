#pragma once
// The rig: Simulated / Arduino DAQ + supply (a rig file) / Replay of a recording; the DAQ
// and SCPI ports (QSerialPortInfo's list plus any typed path - a pty is not in the list),
// baud, rig file, speed; the folder runs are recorded into; and the live status as the
// devices confirm it: connected, sample rate, lost samples, checksum errors, watchdog,
// output read back vs requested (a mismatch is flagged), the interlock's temperature.
#include <QWidget>

#include <optional>

#include "app/session/session_settings.h"
#include "app/session/session_stats.h"
#include "devices/common/device_fault.h"
#include "devices/rig/live_rig.h"

class QButtonGroup;
class QComboBox;
class QDoubleSpinBox;
class QCheckBox;
class QLabel;
class QFormLayout;
class QGroupBox;
class QLineEdit;
class QPushButton;
class QStackedWidget;

namespace sma::gui {

class DevicesPanel : public QWidget {
    Q_OBJECT
public:
    explicit DevicesPanel(QWidget* parent = nullptr);

    app::RigChoice choice() const;
    void setChoice(const app::RigChoice& c);
    QString sessionDir() const;
    void setSessionDir(const QString& dir);

    void showState(const QString& state);
    void showStats(const app::SessionStats& s);
    void showFault(const dev::DeviceFault& f);
    void setRunning(bool running); // the choice cannot change during a run
    QString statusText() const;    // for tests

public slots:
    void refreshPorts();

signals:
    void choiceChanged();

private:
    QWidget* buildSimulatedPage();
    QWidget* buildRigFilePage(QPushButton*& rescan);
    QWidget* buildReplayPage();
    void fitPage(int current);
    QFormLayout* buildCommonSettings();
    QGroupBox* buildStatusBox();
    void connectChoiceSignals(QPushButton* rescan);

    QComboBox* kind_;
    QStackedWidget* pages_;
    QComboBox* daqPort_;
    QComboBox* psuPort_;
    QComboBox* baud_;
    QLineEdit* rigFile_;
    QLineEdit* replayFile_;
    QDoubleSpinBox* speed_;
    QDoubleSpinBox* rateHz_;
    QCheckBox* fast_;
    // The simulated wire against the filter's set: h x, Cv x, temperatures + °C, series R, stiffness x.
    QDoubleSpinBox *wireH_, *wireCv_, *wireDT_, *wireRs_, *wireK_;
    QLineEdit* sessionDir_;
    QLabel *state_, *rate_, *lost_, *link_, *watchdog_, *output_, *temp_;
};

} // namespace sma::gui
