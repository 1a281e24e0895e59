#pragma once
// The main window: wiring only. Docks (layout persisted with QSettings): Setup (rig,
// waveform, filter, parameters), state views (phase diagram, hysteresis), replay and
// offline analysis; the time views in the middle; run controls and E-STOP on top; the
// status bar below. The session controller owns the run; the views only draw.
#include <QMainWindow>
#include <QPointer>

#include <memory>
#include <optional>

#include "app/gui/session_file.h"
#include "app/session/recording_player.h"
#include "app/session/session_controller.h"
#include "widgets/plot/frame_clock.h"
#include "widgets/plot/plot_palette.h"

class QDockWidget;
class QMenu;
class QScrollArea;
class QSettings;
class QTabWidget;

namespace sma::ui {
class ParameterSetEditor;
class WaveformDesigner;
} // namespace sma::ui

namespace sma::gui {

class AnalysisPanel;
class CalibrationPanel;
class DevicesPanel;
class FilterPanel;
class ControlPanel;
class LiveData;
class LiveViews;
class ReplayPanel;
class RunToolbar;
class StateViews;
class StatusBarMessage;
class StatusPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    // preferencesFile: an ini file for the preferences (tests); empty: the user's QSettings.
    explicit MainWindow(const QString& preferencesFile = {}, QWidget* parent = nullptr);
    ~MainWindow() override;

    // The settings the panels describe, or the problems (each naming the field).
    std::optional<app::SessionSettings> collectSettings(QStringList* problems = nullptr) const;
    void applySettings(const app::SessionSettings& s);
    QString startRun();  // empty on success, else why it did not start
    bool saveSession(const QString& path, QString* error = nullptr);
    bool openSession(const QString& path, QString* error = nullptr);
    bool openRecording(const QString& path, QString* error = nullptr); // replay in the live views
    void openAnalysis(const QString& path);
    QStringList exportPlots(const QString& dir, const QString& ext);
    QString exportCsv(const QString& path, bool visibleOnly);
    void setAppearance(const ui::PlotAppearance& a);
    ui::PlotAppearance appearance() const { return look_; }
    void showView(const QString& name); // one of viewNames()
    static const QStringList& viewNames(); // plots, phase, hysteresis, waveform, parameters, analysis, rig, filter, replay
    QWidget* viewWidget(const QString& name) const; // the dock (or the plot area) that shows it
    QJsonObject guiState() const;
    void applyGuiState(const QJsonObject& o);

    app::SessionController* session() { return &session_; }
    app::RecordingPlayer* player() { return &player_; }
    LiveData* data() const { return data_; }
    LiveViews* liveViews() const { return views_; }
    StateViews* stateViews() const { return stateViews_; }
    RunToolbar* toolbar() const { return toolbar_; }
    DevicesPanel* devicesPanel() const { return devices_; }
    FilterPanel* filterPanel() const { return filter_; }
    ui::WaveformDesigner* waveformDesigner() const { return designer_; }
    ui::ParameterSetEditor* parameterEditor() const { return params_; }
    AnalysisPanel* analysisPanel() const { return analysis_; }
    StatusPanel* statusPanel() const { return status_; }
    ui::FrameClock* frameClock() { return &clock_; }
    CalibrationPanel* calibrationPanel(); // the Calibrate window, created on first use
    // A calibration wrote a new set: offers to load it for the next run (tests: accept without asking).
    void offerCalibratedParams(const QString& path);
    void setAutoAcceptCalibratedParams(bool on) { autoAcceptCalibrated_ = on; }
    QString paramsSpec() const { return paramsSpec_; }
    // A transient message in the status bar (status_bar_message.h).
    void showStatus(const QString& text, int timeoutMs);
    StatusBarMessage* statusMessage() const { return message_; }
    QString lastRecording() const { return lastRecording_; }
    // The window's size on a screen with this available area: at most `maximum`, with room for
    // the frame, never below `minimum` (the layout's own).
    static QSize fittedSize(const QRect& available, const QSize& minimum, const QSize& maximum = QSize(1800, 1050));
    static constexpr int kMinPlotsHeight = 540; // the six time views (3 rows) stay readable above a bottom dock
    static constexpr int kMinAnalysisHeight = 420; // less room than this below the views: analysis opens floating

protected:
    void closeEvent(QCloseEvent* e) override;
    void showEvent(QShowEvent* e) override;

private:
    void buildDocks();
    void buildMenus();  // the five below, then the recent sessions
    void buildFileMenu();
    void buildRunMenu();
    void buildCalibrateMenu();
    void buildViewMenu();
    void buildHelpMenu();
    void connectSession();
    void onState(app::SessionState s);
    void onParamsEdited(bool valid);
    void updateRigLimit();
    void rememberRecent(const QString& path);
    void rebuildRecentMenu();
    void restorePreferences();
    void savePreferences();
    void rememberSettings(const app::SessionSettings& s);
    void restoreLastSettings();
    void setLastRecording(const QString& path);
    QString inSessionDir(const QString& fileName) const;
    QRect availableArea() const;
    void showBottomDock(QDockWidget* dock, int fifths);
    QScrollArea* scrolled(QWidget* w);

    std::unique_ptr<QSettings> prefs_;
    app::SessionController session_;
    app::RecordingPlayer player_;
    ui::FrameClock clock_;
    LiveData* data_;
    LiveViews* views_;
    StateViews* stateViews_;
    RunToolbar* toolbar_;
    DevicesPanel* devices_;
    FilterPanel* filter_;
    ControlPanel* control_ = nullptr;  // the Control tab (issue 23)
    ui::WaveformDesigner* designer_;
    ui::ParameterSetEditor* params_;
    AnalysisPanel* analysis_;
    ReplayPanel* replay_;
    StatusBarMessage* message_;
    StatusPanel* status_;
    CalibrationPanel* calibration_ = nullptr;
    bool autoAcceptCalibrated_ = false;
    InitialState lastInitial_; // the last valid set's: what the Filter tab shows while the set is invalid
    ParameterUncertainty lastKnown_;
    QTabWidget* setupTabs_;
    QDockWidget *setupDock_, *stateDock_, *replayDock_, *analysisDock_;
    QMenu* recentMenu_ = nullptr;
    QString paramsSpec_ = QStringLiteral("thesis-table-3.1");
    QString lastRecording_;
    ui::PlotAppearance look_;
    QByteArray defaultState_;
    bool firstLayout_ = false;
    bool closeAfterStop_ = false; // the window was closed during a run: close once it has stopped
};

} // namespace sma::gui
