#include "app/gui/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QMenuBar>
#include <QMessageBox>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStyle>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>

#include <algorithm>
#include <cmath>

#include "app/gui/analysis_panel.h"
#include "app/gui/calibration/calibration_panel.h"
#include "app/gui/devices_panel.h"
#include "app/gui/control_panel.h"
#include "app/gui/filter_panel.h"
#include "app/gui/live_data.h"
#include "app/gui/live_views.h"
#include "app/gui/replay_panel.h"
#include "app/gui/run_toolbar.h"
#include "app/gui/state_views.h"
#include "app/gui/status_bar_message.h"
#include "app/gui/status_panel.h"
#include "app/gui/theme.h"
#include "app/session/recording_export.h"
#include "json/json_value.h"
#include "devices/rig/rig_config.h"
#include "io/recording_format.h"
#include "widgets/editors/parameter_set_editor.h"
#include "widgets/editors/waveform_designer.h"

namespace sma::gui {

MainWindow::MainWindow(const QString& preferencesFile, QWidget* parent)
    : QMainWindow(parent),
      prefs_(preferencesFile.isEmpty() ? std::make_unique<QSettings>()
                                       : std::make_unique<QSettings>(preferencesFile, QSettings::IniFormat)),
      data_(new LiveData(this)) {
    setWindowTitle(tr("SMA SelfSense"));
    setObjectName(QStringLiteral("mainWindow"));
    setDockNestingEnabled(true);
    views_ = new LiveViews(data_, this);
    setCentralWidget(views_);
    toolbar_ = new RunToolbar(this);
    addToolBar(Qt::TopToolBarArea, toolbar_);
    addAction(toolbar_->estopAction()); // Esc: while a run is live and this window is active (run_toolbar.h)
    message_ = new StatusBarMessage(statusBar());
    statusBar()->addWidget(message_, 1);
    status_ = new StatusPanel(statusBar());
    buildDocks();
    buildMenus();
    connectSession();

    connect(&clock_, &ui::FrameClock::frame, views_, &LiveViews::refresh);
    connect(&clock_, &ui::FrameClock::frame, stateViews_, &StateViews::refresh);
    connect(&clock_, &ui::FrameClock::frame, analysis_, &AnalysisPanel::refreshPlots);
    connect(&clock_, &ui::FrameClock::frame, control_, &ControlPanel::refresh);
    connect(&session_, &app::SessionController::measured, control_, &ControlPanel::addMeasured);
    connect(control_, &ControlPanel::startRequested, this, [this] {
        const QString e = startRun();
        if (!e.isEmpty()) showStatus(e, 10000);
    });
    clock_.start();

    // Sized to the screen it opens on (a 1366x768 laptop too), at most 1800x1050.
    setupDock_->setMinimumWidth(260);
    stateDock_->setMinimumWidth(300);
    views_->setMinimumHeight(kMinPlotsHeight);
    resize(fittedSize(availableArea(), minimumSizeHint()));
    restorePreferences();
    onParamsEdited(params_->isValid());
    updateRigLimit();
    onState(app::SessionState::Idle);
}

MainWindow::~MainWindow() = default;

void MainWindow::buildDocks() {
    setupTabs_ = new QTabWidget(this);
    devices_ = new DevicesPanel(setupTabs_);
    designer_ = new ui::WaveformDesigner(setupTabs_);
    filter_ = new FilterPanel(setupTabs_);
    params_ = new ui::ParameterSetEditor(setupTabs_);
    // Each tab scrolls rather than widening the dock: on a laptop screen the time views need the width.
    setupTabs_->addTab(scrolled(devices_), tr("Rig"));
    setupTabs_->addTab(scrolled(designer_), tr("Waveform"));
    setupTabs_->addTab(scrolled(filter_), tr("Filter"));
    setupTabs_->addTab(params_, tr("Parameters")); // scrolls by itself
    control_ = new ControlPanel(&data_->estimates(), ecol::delta, setupTabs_);
    setupTabs_->addTab(scrolled(control_), tr("Control"));
    setupDock_ = new QDockWidget(tr("Setup"), this);
    setupDock_->setObjectName(QStringLiteral("setupDock"));
    setupDock_->setWidget(setupTabs_);
    addDockWidget(Qt::LeftDockWidgetArea, setupDock_);

    stateViews_ = new StateViews(data_, this);
    stateDock_ = new QDockWidget(tr("Phase diagram and hysteresis"), this);
    stateDock_->setObjectName(QStringLiteral("stateDock"));
    stateDock_->setWidget(stateViews_);
    addDockWidget(Qt::RightDockWidgetArea, stateDock_);

    replay_ = new ReplayPanel(&player_, this);
    replayDock_ = new QDockWidget(tr("Replay"), this);
    replayDock_->setObjectName(QStringLiteral("replayDock"));
    replayDock_->setWidget(replay_);
    addDockWidget(Qt::BottomDockWidgetArea, replayDock_);
    analysis_ = new AnalysisPanel(this);
    analysisDock_ = new QDockWidget(tr("Offline analysis"), this);
    analysisDock_->setObjectName(QStringLiteral("analysisDock"));
    analysisDock_->setWidget(scrolled(analysis_)); // its minimum height never grows the window
    addDockWidget(Qt::BottomDockWidgetArea, analysisDock_);
    tabifyDockWidget(replayDock_, analysisDock_);
    replayDock_->hide();
    analysisDock_->hide();

    connect(params_, &ui::ParameterSetEditor::paramsEdited, this, &MainWindow::onParamsEdited);
    connect(filter_, &FilterPanel::fieldEdited, params_,
            [this](const QString& f, const QString& t) { params_->setFieldText(f, t); });
    connect(filter_, &FilterPanel::editParamsRequested, this, [this] { showView(QStringLiteral("parameters")); });
    connect(devices_, &DevicesPanel::choiceChanged, this, &MainWindow::updateRigLimit);
    connect(replay_, &ReplayPanel::message, this, [this](const QString& m) { showStatus(m, 8000); });
    connect(analysis_, &AnalysisPanel::message, this, [this](const QString& m) { showStatus(m, 8000); });

    // Replay of a recording feeds the same views.
    connect(&player_, &app::RecordingPlayer::rowsReset, this, [this] {
        data_->clear(ui::Retention::keepAll());
        if (auto r = player_.recording()) data_->setRecordingEvents(*r);
    });
    connect(&player_, &app::RecordingPlayer::rowsRevealed, this, [this](std::size_t a, std::size_t b) {
        if (auto r = player_.recording()) data_->addRecordingRows(*r, a, b);
    });
    connect(&player_, &app::RecordingPlayer::positionChanged, this, [this](double t) {
        const double t0 = player_.hasLoop() ? player_.loopStart() : player_.startTime();
        stateViews_->setTimeRange(t0, t);
    });
}

void MainWindow::buildMenus() {
    buildFileMenu();
    buildRunMenu();
    buildCalibrateMenu();
    buildViewMenu();
    buildHelpMenu();
    rebuildRecentMenu();
}

void MainWindow::buildFileMenu() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("Open session…"), QKeySequence::Open, this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Open session"), devices_->sessionDir(), tr("Sessions (*.json)"));
        QString err;
        if (!p.isEmpty() && !openSession(p, &err)) QMessageBox::warning(this, tr("Open session"), err);
    });
    file->addAction(tr("Save session…"), QKeySequence::Save, this, [this] {
        const QString p = QFileDialog::getSaveFileName(this, tr("Save session"), inSessionDir(QStringLiteral("session.json")), tr("Sessions (*.json)"));
        QString err;
        if (!p.isEmpty() && !saveSession(p, &err)) QMessageBox::warning(this, tr("Save session"), err);
    });
    recentMenu_ = file->addMenu(tr("Recent sessions"));
    file->addSeparator();
    file->addAction(tr("Open recording (replay)…"), this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Open recording"), devices_->sessionDir(), tr("Recordings (*.csv)"));
        QString err;
        if (!p.isEmpty() && !openRecording(p, &err)) QMessageBox::warning(this, tr("Open recording"), err);
    });
    file->addAction(tr("Offline analysis…"), this, [this] {
        const QString p = QFileDialog::getOpenFileName(this, tr("Recording to analyse"), devices_->sessionDir(), tr("Recordings (*.csv)"));
        if (!p.isEmpty()) openAnalysis(p);
    });
    file->addSeparator();
    for (bool visible : {false, true})
        file->addAction(visible ? tr("Export CSV (visible range)…") : tr("Export CSV (all)…"), this, [this, visible] {
            const QString p = QFileDialog::getSaveFileName(this, tr("Export CSV"), inSessionDir(QStringLiteral("export.csv")), tr("CSV (*.csv)"));
            if (p.isEmpty()) return;
            const QString err = exportCsv(p, visible);
            showStatus(err.isEmpty() ? tr("written: %1").arg(p) : err, 8000);
        });
    for (const char* ext : {"png", "svg"})
        file->addAction(tr("Export all plots as %1…").arg(QString::fromLatin1(ext).toUpper()), this, [this, ext] {
            const QString dir = QFileDialog::getExistingDirectory(this, tr("Export plots into"), devices_->sessionDir());
            if (dir.isEmpty()) return;
            const QStringList errors = exportPlots(dir, QString::fromLatin1(ext));
            showStatus(errors.isEmpty() ? tr("plots written to %1").arg(dir) : errors.join(QStringLiteral("; ")), 8000);
        });
    file->addSeparator();
    file->addAction(tr("Quit"), QKeySequence::Quit, this, &QWidget::close);
}

void MainWindow::buildRunMenu() {
    QMenu* run = menuBar()->addMenu(tr("&Run"));
    run->addAction(toolbar_->startAction());
    run->addAction(toolbar_->pauseAction());
    run->addAction(toolbar_->stopAction());
    run->addAction(toolbar_->markAction());
    run->addSeparator();
    run->addAction(toolbar_->estopAction());
}

void MainWindow::buildCalibrateMenu() {
    QMenu* calibrate = menuBar()->addMenu(tr("&Calibrate"));
    const std::pair<CalibrationPanel::Tab, QString> workflows[] = {
        {CalibrationPanel::Stiffness, tr("Spring stiffness…")},     {CalibrationPanel::BeamModulus, tr("Beam modulus…")},
        {CalibrationPanel::Noise, tr("Measurement noise…")},        {CalibrationPanel::QSweep, tr("Process-noise sweep…")},
        {CalibrationPanel::Heat, tr("Heat-transfer fit…")},         {CalibrationPanel::Temperatures, tr("Transformation temperatures…")},
        {CalibrationPanel::Wire, tr("Wire (resistivities, resistance model, pre-stress)…")},
        {CalibrationPanel::Ann, tr("Neural network (ANN-I / ANN-II, thesis 6.3)…")},
        {CalibrationPanel::Control, tr("Controller gains (calibrate control)…")}};
    for (const auto& [tab, label] : workflows)
        calibrate->addAction(label, this, [this, tab] {
            CalibrationPanel* c = calibrationPanel();
            c->showTab(tab);
            c->show();
            c->raise();
            c->activateWindow();
        });
}

void MainWindow::buildViewMenu() {
    QMenu* view = menuBar()->addMenu(tr("&View"));
    view->addAction(tr("Follow all views"), QKeySequence(Qt::Key_F), views_, &LiveViews::followAll);
    QAction* dark = view->addAction(tr("Dark theme"));
    dark->setCheckable(true);
    connect(dark, &QAction::toggled, this, [this](bool on) {
        ui::PlotAppearance a = look_;
        a.dark = on;
        setAppearance(a);
    });
    dark->setObjectName(QStringLiteral("darkAction"));
    QAction* smooth = view->addAction(tr("Smooth lines (antialiasing)"));
    smooth->setObjectName(QStringLiteral("smoothAction"));
    smooth->setCheckable(true);
    smooth->setToolTip(tr("Costs most of the drawing time at high sample rates; exports are always smooth"));
    connect(smooth, &QAction::toggled, this, [this](bool on) {
        ui::PlotAppearance a = look_;
        a.antialias = on;
        setAppearance(a);
    });
    QMenu* width = view->addMenu(tr("Line width"));
    auto* widths = new QActionGroup(this);
    for (double w : {1.0, 1.5, 2.5, 4.0}) {
        QAction* a = width->addAction(tr("%1 px").arg(w));
        a->setCheckable(true);
        a->setChecked(w == look_.lineWidth);
        widths->addAction(a);
        connect(a, &QAction::triggered, this, [this, w] {
            ui::PlotAppearance p = look_;
            p.lineWidth = w;
            setAppearance(p);
        });
    }
    view->addSeparator();
    for (QDockWidget* d : {setupDock_, stateDock_, replayDock_, analysisDock_}) view->addAction(d->toggleViewAction());
    view->addAction(tr("Reset layout"), this, [this] { restoreState(defaultState_); });
}

void MainWindow::buildHelpMenu() {
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("About"), this, [this] {
        QMessageBox::about(this, tr("About SMA SelfSense"),
                           tr("<b>SMA SelfSense %1</b><p>Self-sensing of shape-memory-alloy wire actuators: the state of "
                              "the wire (temperature, stress, martensite fractions, displacement) estimated from its "
                              "resistance with Kalman filters.</p><p>Esc: emergency stop · Ctrl+R start · Ctrl+. stop · "
                              "Ctrl+M event marker · Space play/pause in replay.</p><p>Recordings: format %2, written as "
                              "app_version %1 (docs/recording-format.md).</p>")
                               .arg(QApplication::applicationVersion())
                               .arg(sma::kRecordingFormatVersion));
    });
}

void MainWindow::connectSession() {
    connect(toolbar_, &RunToolbar::startRequested, this, [this] {
        const QString err = startRun();
        if (!err.isEmpty()) {
            showStatus(err, 15000);
            QMessageBox* box = new QMessageBox(QMessageBox::Warning, tr("Cannot start"), err, QMessageBox::Ok, this);
            box->setAttribute(Qt::WA_DeleteOnClose);
            box->open();
        }
    });
    connect(toolbar_, &RunToolbar::pauseRequested, &session_, &app::SessionController::pause);
    connect(toolbar_, &RunToolbar::resumeRequested, &session_, &app::SessionController::resume);
    connect(toolbar_, &RunToolbar::stopRequested, &session_, &app::SessionController::stop);
    connect(toolbar_, &RunToolbar::emergencyStopRequested, &session_, &app::SessionController::emergencyStop);
    connect(toolbar_, &RunToolbar::eventNote, &session_, &app::SessionController::addEvent);

    connect(&session_, &app::SessionController::measured, data_, &LiveData::addMeasured);
    connect(&session_, &app::SessionController::estimated, data_, &LiveData::addEstimates);
    connect(&session_, &app::SessionController::eventAdded, data_, &LiveData::addEvent);
    connect(&session_, &app::SessionController::stateChanged, this, &MainWindow::onState);
    connect(&session_, &app::SessionController::progress, toolbar_, &RunToolbar::setProgress);
    connect(&session_, &app::SessionController::statsChanged, this, [this] {
        status_->showStats(session_.stats());
        devices_->showStats(session_.stats());
    });
    connect(&session_, &app::SessionController::message, this, [this](const QString& m) { showStatus(m, 10000); });
    connect(&session_, &app::SessionController::deviceFault, devices_, &DevicesPanel::showFault);
    connect(&session_, &app::SessionController::recordingStarted, this, [this](const QString& p) {
        status_->showRecording(p, true);
        setLastRecording(p);
    });
    connect(&session_, &app::SessionController::recordingClosed, this, [this](const QString& p) {
        status_->showRecording(p, false);
        setLastRecording(p);
        rememberRecent(session_.sessionJsonPath());
    });
    connect(&session_, &app::SessionController::finished, this, [this] {
        if (closeAfterStop_) QTimer::singleShot(0, this, &QWidget::close);
    });
}

void MainWindow::onState(app::SessionState s) {
    toolbar_->setState(s);
    devices_->showState(QString::fromLatin1(app::toString(s)));
    const bool active = session_.isActive();
    devices_->setRunning(active);
    // Esc is an E-STOP only while there is a run to stop (the red button stays enabled).
    toolbar_->estopAction()->setEnabled(active);
    filter_->setRunning(active);
    designer_->setEnabled(!active);
    params_->setEnabled(!active);
}

void MainWindow::onParamsEdited(bool valid) {
    const QStringList errs = params_->errors();
    // An invalid set keeps showing the last valid initial state (not zeros) while the error is fixed.
    if (auto p = params_->params()) {
        lastInitial_ = p->initial;
        lastKnown_ = p->uncertainty;
    }
    filter_->showParams(params_->fieldText(QStringLiteral("name")), valid, errs.isEmpty() ? QString() : errs.front(),
                        lastInitial_, lastKnown_);
    if (auto p = params_->params()) stateViews_->setMaterial(p->material);
}

void MainWindow::updateRigLimit() {
    const app::RigChoice c = devices_->choice();
    double limit = NAN;
    try {
        if (c.kind == app::RigChoice::Kind::Simulated) limit = dev::defaultSimulatedRig().limits.maxVoltage_V;
        else if (c.kind == app::RigChoice::Kind::RigFile && !c.rigFile.empty())
            limit = dev::loadRigConfig(c.rigFile).limits.maxVoltage_V;
    } catch (const std::exception& e) {
        showStatus(QString::fromStdString(e.what()), 10000);
    }
    designer_->setRigLimit(limit);
}

std::optional<app::SessionSettings> MainWindow::collectSettings(QStringList* problems) const {
    QStringList errs;
    app::SessionSettings s = session_.settings();
    s.rig = devices_->choice();
    s.rig.recordTruth = true;  // the simulated rig's recordings always carry their truth (others have none)
    QString werr;
    if (auto w = designer_->waveform(&werr)) s.waveform = *w;
    else errs << tr("waveform: %1").arg(werr);
    s.filter = filter_->choice();
    s.system = filter_->system();
    if (auto p = params_->params()) s.params = *p;
    else errs << tr("parameter set: %1").arg(params_->errors().join(QStringLiteral("; ")));
    s.paramsSpec = paramsSpec_.toStdString();
    s.sessionDir = devices_->sessionDir().toStdString();
    s.outPath.clear();
    QString cerr;
    if (auto c = control_->choice(&cerr)) s.control = *c;
    else errs << cerr;
    for (const auto& p : s.problems())
        if (!errs.join(QString()).contains(QString::fromStdString(p))) errs << QString::fromStdString(p);
    if (problems) *problems = errs;
    if (!errs.isEmpty()) return std::nullopt;
    return s;
}

void MainWindow::applySettings(const app::SessionSettings& s) {
    devices_->setChoice(s.rig);
    devices_->setSessionDir(QString::fromStdString(s.sessionDir));
    designer_->setWaveform(s.waveform);
    filter_->setChoice(s.filter);
    filter_->setSystem(s.system);
    params_->setParams(s.params);
    control_->setChoice(s.control);
    paramsSpec_ = QString::fromStdString(s.paramsSpec);
    session_.configure(s);
    updateRigLimit();
}

QString MainWindow::startRun() {
    if (session_.isActive()) return tr("a run is in progress");
    QStringList problems;
    auto s = collectSettings(&problems);
    if (!s) return tr("cannot start:\n%1").arg(problems.join('\n'));
    const QStringList refused = session_.configure(*s);
    if (!refused.isEmpty()) return tr("cannot start:\n%1").arg(refused.join('\n'));
    player_.close();
    replayDock_->hide();
    data_->clear();
    control_->clear();
    views_->followAll();
    views_->resetExpand();
    stateViews_->followLive();
    session_.start();
    rememberSettings(*s);
    return session_.state() == app::SessionState::Faulted ? tr("the run did not start (see the status bar)") : QString();
}

QJsonObject MainWindow::guiState() const {
    QJsonObject g;
    g[QStringLiteral("views")] = views_->saveState();
    g[QStringLiteral("state_views")] = stateViews_->saveState();
    g[QStringLiteral("dark")] = look_.dark;
    g[QStringLiteral("line_width")] = look_.lineWidth;
    g[QStringLiteral("antialias")] = look_.antialias;
    g[QStringLiteral("setup_tab")] = setupTabs_->currentIndex();
    g[QStringLiteral("window_state")] = QString::fromLatin1(saveState().toBase64());
    g[QStringLiteral("geometry")] = QString::fromLatin1(saveGeometry().toBase64());
    return g;
}

void MainWindow::applyGuiState(const QJsonObject& g) {
    if (g.isEmpty()) return;
    ui::PlotAppearance a;
    a.dark = g.value(QStringLiteral("dark")).toBool(false);
    a.lineWidth = g.value(QStringLiteral("line_width")).toDouble(1.0);
    a.antialias = g.value(QStringLiteral("antialias")).toBool(false);
    setAppearance(a);
    setupTabs_->setCurrentIndex(g.value(QStringLiteral("setup_tab")).toInt(0));
    restoreGeometry(QByteArray::fromBase64(g.value(QStringLiteral("geometry")).toString().toLatin1()));
    if (restoreState(QByteArray::fromBase64(g.value(QStringLiteral("window_state")).toString().toLatin1())))
        firstLayout_ = false; // the session's layout wins over the first-start default
    views_->restoreState(g.value(QStringLiteral("views")).toObject());
    stateViews_->restoreState(g.value(QStringLiteral("state_views")).toObject());
}

bool MainWindow::saveSession(const QString& path, QString* error) {
    QStringList problems;
    auto s = collectSettings(&problems);
    if (!s) {
        if (error) *error = problems.join('\n');
        return false;
    }
    try {
        writeSessionFile(path, SessionFile{*s, guiState()});
        rememberRecent(path);
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

bool MainWindow::openSession(const QString& path, QString* error) {
    if (session_.isActive()) {
        if (error) *error = tr("a run is in progress: stop it first");
        return false;
    }
    try {
        const SessionFile f = readSessionFile(path);
        applySettings(f.settings);
        applyGuiState(f.gui);
        rememberRecent(path);
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

bool MainWindow::openRecording(const QString& path, QString* error) {
    if (session_.isActive()) {
        if (error) *error = tr("a run is in progress: stop it first");
        return false;
    }
    if (!player_.open(path, error)) return false;
    showBottomDock(replayDock_, 0);
    views_->followAll();
    views_->resetExpand();
    player_.seek(player_.endTime()); // show it all; Space plays it again from the start
    status_->showRecording(path, false);
    setLastRecording(path);
    return true;
}

void MainWindow::openAnalysis(const QString& path) {
    analysis_->setStartFolder(devices_->sessionDir());
    if (!path.isEmpty()) analysis_->openRecording(path);
    showView(QStringLiteral("analysis"));
}

QStringList MainWindow::exportPlots(const QString& dir, const QString& ext) {
    QStringList errors = views_->exportAll(dir, ext);
    errors << stateViews_->exportAll(dir, ext);
    return errors;
}

QString MainWindow::exportCsv(const QString& path, bool visibleOnly) {
    const QString src = player_.isOpen() ? player_.path() : session_.recordingPath();
    if (src.isEmpty()) return tr("nothing recorded yet");
    double t0 = -INFINITY, t1 = INFINITY;
    if (visibleOnly) std::tie(t0, t1) = views_->visibleRange();
    try {
        app::exportRecordingRange(src.toStdString(), path.toStdString(), t0, t1);
        return {};
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
}

void MainWindow::setAppearance(const ui::PlotAppearance& a) {
    look_ = a;
    applyTheme(a.dark);
    for (auto [name, on] : {std::pair{"darkAction", a.dark}, std::pair{"smoothAction", a.antialias}})
        if (auto* act = findChild<QAction*>(QString::fromLatin1(name))) {
            QSignalBlocker b(act);
            act->setChecked(on);
        }
    views_->setAppearance(a);
    stateViews_->setAppearance(a);
    designer_->setAppearance(a);
    analysis_->setAppearance(a);
    if (calibration_) calibration_->setAppearance(a);
}

CalibrationPanel* MainWindow::calibrationPanel() {
    if (!calibration_) {
        // A window of its own (non-modal, closes with the main window): the panels need room for their plots.
        calibration_ = new CalibrationPanel(this);
        calibration_->setWindowFlag(Qt::Window);
        calibration_->resize(fittedSize(availableArea(), calibration_->minimumSizeHint(), QSize(1300, 800)));
        calibration_->setAppearance(look_);
        calibration_->setStartFolder(devices_->sessionDir());
        calibration_->setLastRecording(lastRecording_);
        connect(calibration_, &CalibrationPanel::parameterFileWritten, this, &MainWindow::offerCalibratedParams);
        // "Use in the filter" from the noise and Q-sweep tabs: the next run takes them (a running
        // one keeps its settings; the filter panel is locked while it runs).
        connect(calibration_, &CalibrationPanel::measurementVarianceChosen, this, [this](double r) {
            app::FilterChoice c = filter_->choice();
            c.settings.r = r;
            filter_->setChoice(c);
            showStatus(tr("filter measurement variance r = %1 Ω² (from the noise calibration)").arg(r, 0, 'g', 4), 10000);
        });
        // A trained network becomes a filter: selectable for the next run and in the offline analysis.
        connect(calibration_, &CalibrationPanel::annFilterChosen, this, [this](const QString& name) {
            filter_->addFilter(name);
            analysis_->addFilter(name);
            showStatus(tr("filter %1 offered to runs and the offline analysis").arg(name), 10000);
        });
        connect(calibration_, &CalibrationPanel::processNoiseChosen, this, [this](double q) {
            app::FilterChoice c = filter_->choice();
            c.settings.q = q;
            filter_->setChoice(c);
            showStatus(tr("filter process noise q = %1 (from the Q sweep)").arg(q, 0, 'g', 4), 10000);
        });
    }
    return calibration_;
}

void MainWindow::offerCalibratedParams(const QString& path) {
    showStatus(tr("calibrated parameter set written: %1").arg(path), 10000);
    if (session_.isActive() || !params_->isEnabled()) return;
    // Offer, never impose: the operator may calibrate several things before switching sets.
    if (!autoAcceptCalibrated_ &&
        QMessageBox::question(this, tr("Calibrated parameter set"),
                              tr("The calibrated set was written to\n%1\n\nUse it for the next run?").arg(path)) !=
            QMessageBox::Yes)
        return;
    QString err;
    if (params_->loadFile(path, &err)) {
        paramsSpec_ = path;
        showStatus(tr("parameter set in use: %1").arg(path), 10000);
    } else {
        QMessageBox::warning(this, tr("Calibrated parameter set"), err);
    }
}

const QStringList& MainWindow::viewNames() {
    static const QStringList names{QStringLiteral("plots"),      QStringLiteral("phase"),    QStringLiteral("hysteresis"),
                                   QStringLiteral("waveform"),   QStringLiteral("parameters"), QStringLiteral("analysis"),
                                   QStringLiteral("rig"),        QStringLiteral("filter"),   QStringLiteral("replay"),
                                   QStringLiteral("control")};
    return names;
}

void MainWindow::showView(const QString& name) {
    if (name == QLatin1String("phase") || name == QLatin1String("hysteresis")) {
        stateDock_->show();
        stateViews_->setCurrentIndex(name == QLatin1String("phase") ? 0 : 1);
    } else if (name == QLatin1String("rig") || name == QLatin1String("waveform") || name == QLatin1String("filter") ||
               name == QLatin1String("parameters")) {
        setupDock_->show();
        setupTabs_->setCurrentIndex(name == QLatin1String("rig") ? 0 : name == QLatin1String("waveform") ? 1
                                    : name == QLatin1String("filter")                                   ? 2
                                                                                                        : 3);
    } else if (name == QLatin1String("control")) {
        setupDock_->show();
        // The tab's widget is the scroll area around the panel, not the panel itself.
        for (int i = 0; i < setupTabs_->count(); ++i)
            if (setupTabs_->widget(i)->isAncestorOf(control_)) setupTabs_->setCurrentIndex(i);
    } else if (name == QLatin1String("analysis")) {
        showBottomDock(analysisDock_, 3);
    } else if (name == QLatin1String("replay")) {
        showBottomDock(replayDock_, 0);
    }
}

QWidget* MainWindow::viewWidget(const QString& name) const {
    if (name == QLatin1String("phase") || name == QLatin1String("hysteresis")) return stateDock_;
    if (name == QLatin1String("analysis")) return analysisDock_;
    if (name == QLatin1String("replay")) return replayDock_;
    if (name == QLatin1String("plots")) return views_;
    if (name == QLatin1String("rig") || name == QLatin1String("waveform") || name == QLatin1String("filter") ||
        name == QLatin1String("parameters") || name == QLatin1String("control"))
        return setupDock_;
    return nullptr;
}

void MainWindow::rememberRecent(const QString& path) {
    if (path.isEmpty()) return;
    QStringList recent = prefs_->value(QStringLiteral("recentSessions")).toStringList();
    recent.removeAll(path);
    recent.prepend(path);
    while (recent.size() > 10) recent.removeLast();
    prefs_->setValue(QStringLiteral("recentSessions"), recent);
    rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
    if (!recentMenu_) return;
    recentMenu_->clear();
    const QStringList recent = prefs_->value(QStringLiteral("recentSessions")).toStringList();
    for (const QString& p : recent)
        recentMenu_->addAction(p, this, [this, p] {
            QString err;
            if (!openSession(p, &err)) showStatus(err, 10000);
        });
    recentMenu_->setEnabled(!recent.isEmpty());
}

void MainWindow::restorePreferences() {
    defaultState_ = saveState();
    restoreGeometry(prefs_->value(QStringLiteral("geometry")).toByteArray());
    // Saved on a larger screen (or another monitor): shrunk to this one.
    const QRect area = availableArea();
    if (area.isValid() && (width() > area.width() || height() > area.height()))
        resize(fittedSize(area, minimumSizeHint(), size()));
    firstLayout_ = !restoreState(prefs_->value(QStringLiteral("windowState")).toByteArray());
    // Replay and analysis come back when used, not empty at start (they would take the plots' height).
    replayDock_->hide();
    analysisDock_->hide();
    restoreLastSettings();
    ui::PlotAppearance a;
    a.dark = prefs_->value(QStringLiteral("dark"), false).toBool();
    a.lineWidth = prefs_->value(QStringLiteral("lineWidth"), 1.0).toDouble();
    a.antialias = prefs_->value(QStringLiteral("antialias"), false).toBool();
    setAppearance(a);
    views_->setTimeWindow(prefs_->value(QStringLiteral("timeWindow"), 30.0).toDouble());
    const QString defaultDir = QDir(QDir::homePath()).filePath(QStringLiteral("SMA SelfSense sessions"));
    devices_->setSessionDir(prefs_->value(QStringLiteral("sessionDir"), defaultDir).toString());
}

void MainWindow::savePreferences() {
    prefs_->setValue(QStringLiteral("geometry"), saveGeometry());
    prefs_->setValue(QStringLiteral("windowState"), saveState());
    prefs_->setValue(QStringLiteral("dark"), look_.dark);
    prefs_->setValue(QStringLiteral("lineWidth"), look_.lineWidth);
    prefs_->setValue(QStringLiteral("antialias"), look_.antialias);
    prefs_->setValue(QStringLiteral("timeWindow"), views_->timeWindow());
    prefs_->setValue(QStringLiteral("sessionDir"), devices_->sessionDir());
    if (auto s = collectSettings()) rememberSettings(*s);
    prefs_->sync();
}

// The last run's (or, at close, the current) choices: waveform, filter, parameter set, rig and
// ports, as a session's settings, restored at the next start.
void MainWindow::rememberSettings(const app::SessionSettings& s) {
    prefs_->setValue(QStringLiteral("lastSettings"), QString::fromStdString(json::dump(s.toJson())));
}

void MainWindow::restoreLastSettings() {
    lastRecording_ = prefs_->value(QStringLiteral("lastRecording")).toString();
    const QString text = prefs_->value(QStringLiteral("lastSettings")).toString();
    if (text.isEmpty()) return;
    try {
        applySettings(app::SessionSettings::fromJson(json::parse(text.toStdString())));
    } catch (const std::exception& e) {
        // Preferences of another version, or a set file since deleted: the defaults, and why.
        showStatus(tr("last settings not restored: %1").arg(QString::fromStdString(e.what())), 15000);
    }
}

void MainWindow::setLastRecording(const QString& path) {
    if (path.isEmpty()) return;
    lastRecording_ = path;
    prefs_->setValue(QStringLiteral("lastRecording"), path);
    if (calibration_) calibration_->setLastRecording(path);
}

QString MainWindow::inSessionDir(const QString& fileName) const {
    const QString dir = devices_->sessionDir();
    return dir.isEmpty() ? fileName : QDir(dir).filePath(fileName);
}

QRect MainWindow::availableArea() const {
    const QScreen* s = screen() ? screen() : QGuiApplication::primaryScreen();
    return s ? s->availableGeometry() : QRect();
}

QSize MainWindow::fittedSize(const QRect& available, const QSize& minimum, const QSize& maximum) {
    if (!available.isValid()) return maximum;
    // Room for the window manager's frame (title bar, borders), which is outside the widget.
    const QSize room(available.width() - 16, available.height() - 40);
    return maximum.boundedTo(room).expandedTo(minimum);
}

void MainWindow::showBottomDock(QDockWidget* dock, int fifths) {
    // The plots keep their minimum height (kMinPlotsHeight): a dock gets at most what that leaves.
    // Where that is too little for the analysis (a laptop screen), it opens as a window of its own
    // (dock it again by double-clicking its title).
    const int room = centralWidget()->height() + (dock->isVisible() && !dock->isFloating() ? dock->height() : 0) - kMinPlotsHeight;
    const bool floatIt = fifths > 0 && !dock->isVisible() && room < kMinAnalysisHeight;
    if (floatIt) dock->setFloating(true);
    dock->show();
    dock->raise();
    if (floatIt) { // sized once shown (showing a floating dock sizes it to its hint)
        const QRect area = availableArea();
        dock->resize(fittedSize(area, QSize(600, 400), QSize(1300, 800)));
        if (area.isValid()) dock->move(area.center() - QPoint(dock->width() / 2, dock->height() / 2));
    }
    if (fifths > 0 && !dock->isFloating()) resizeDocks({dock}, {height() * fifths / 5}, Qt::Vertical);
}

QScrollArea* MainWindow::scrolled(QWidget* w) {
    auto* area = new QScrollArea(this);
    area->setWidget(w);
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    return area;
}

void MainWindow::showEvent(QShowEvent* e) {
    QMainWindow::showEvent(e);
    if (!firstLayout_) return;
    firstLayout_ = false;
    // First start: docks at useful widths once the window has its size.
    // Their share of the width follows the screen: at 1366 px the time views keep about half.
    // The Setup dock as wide as the Rig tab needs (so it does not scroll sideways), at most 420 px.
    QTimer::singleShot(0, this, [this] {
        const int w = width();
        const int rig = devices_->minimumSizeHint().width() + style()->pixelMetric(QStyle::PM_ScrollBarExtent) + 20;
        resizeDocks({setupDock_, stateDock_}, {std::clamp(std::max(rig, w * 24 / 100), 280, 440), std::clamp(w * 24 / 100, 300, 540)},
                    Qt::Horizontal);
        defaultState_ = saveState();
    });
}

void MainWindow::showStatus(const QString& text, int timeoutMs) { message_->showMessage(text, timeoutMs); }

void MainWindow::closeEvent(QCloseEvent* e) {
    // Closed during a run: stop it the normal way (0 V first, the rig confirms it, the recording
    // gets its stop event and 0 V row) and close when it has finished. A second close while it
    // stops goes ahead; the controller's destructor then zeroes the output and closes the file.
    if (session_.isActive() && !closeAfterStop_) {
        closeAfterStop_ = true;
        session_.addEvent(tr("window closed"));
        session_.stop();
        e->ignore();
        return;
    }
    savePreferences();
    e->accept();
}

} // namespace sma::gui
