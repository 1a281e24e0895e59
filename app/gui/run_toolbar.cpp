#include "app/gui/run_toolbar.h"

#include <QAction>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QStyle>

#include <cmath>

namespace sma::gui {

namespace {
QString mmss(double s) {
    if (!std::isfinite(s)) return QStringLiteral("–");
    const int t = int(std::floor(s));
    return QStringLiteral("%1:%2").arg(t / 60).arg(t % 60, 2, 10, QLatin1Char('0'));
}
} // namespace

RunToolbar::RunToolbar(QWidget* parent) : QToolBar(tr("Run"), parent) {
    setObjectName(QStringLiteral("runToolbar"));
    setMovable(false);
    setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    // E-STOP first: a toolbar too wide for its window folds its last items into the "»" menu,
    // and the emergency stop must never be one of them.
    estopButton_ = new QPushButton(tr("E-STOP"), this);
    estopButton_->setObjectName(QStringLiteral("estopButton"));
    estopButton_->setToolTip(tr("Emergency stop (Esc during a run): every heating output to 0 V at once"));
    estopButton_->setMinimumSize(110, 32);
    estopButton_->setStyleSheet(QStringLiteral(
        "QPushButton{background:#c0392b;color:white;font-weight:bold;font-size:13pt;border:2px solid #7b241c;"
        "border-radius:5px;padding:2px 14px}QPushButton:pressed{background:#7b241c}"));
    addWidget(estopButton_);
    addSeparator();
    start_ = addAction(style()->standardIcon(QStyle::SP_MediaPlay), tr("Start"));
    start_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    start_->setToolTip(tr("Start the run (Ctrl+R): connect, stream, record"));
    pause_ = addAction(style()->standardIcon(QStyle::SP_MediaPause), tr("Pause"));
    pause_->setToolTip(tr("Pause: heating to 0 V, the waveform clock holds; streaming and recording go on"));
    stop_ = addAction(style()->standardIcon(QStyle::SP_MediaStop), tr("Stop"));
    stop_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Period));
    stop_->setToolTip(tr("Stop (Ctrl+.): heating to 0 V first, then the stream stops and the recording closes"));
    addSeparator();
    state_ = new QLabel(tr("idle"), this);
    state_->setMinimumWidth(70);
    addWidget(state_);
    time_ = new QLabel(QStringLiteral("0:00 / –"), this);
    time_->setMinimumWidth(90);
    addWidget(time_);
    progress_ = new QProgressBar(this);
    progress_->setRange(0, 1000);
    progress_->setTextVisible(false);
    progress_->setMaximumWidth(200);
    addWidget(progress_);
    addSeparator();
    note_ = new QLineEdit(this);
    note_->setPlaceholderText(tr("event note (Ctrl+M)"));
    note_->setMaximumWidth(220);
    addWidget(note_);
    mark_ = addAction(tr("Mark"));
    mark_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_M));
    mark_->setToolTip(tr("Drop an event marker with this note into the recording and the plots (Ctrl+M)"));
    estop_ = new QAction(tr("Emergency stop"), this);
    estop_->setShortcut(QKeySequence(Qt::Key_Escape));
    // The main window adds this action to itself and to the Run menu and enables it only while a
    // run is live: Esc is an E-STOP in the main window during a run, and in a dialog (or the
    // calibration window) it is that window's Esc - closing a dialog never stops a run. The red
    // button is always enabled.
    estop_->setShortcutContext(Qt::WindowShortcut);
    estop_->setEnabled(false);

    connect(start_, &QAction::triggered, this, &RunToolbar::startRequested);
    connect(pause_, &QAction::triggered, this, [this] {
        if (paused_) emit resumeRequested();
        else emit pauseRequested();
    });
    connect(stop_, &QAction::triggered, this, &RunToolbar::stopRequested);
    connect(estopButton_, &QPushButton::clicked, this, &RunToolbar::emergencyStopRequested);
    connect(estop_, &QAction::triggered, this, &RunToolbar::emergencyStopRequested);
    auto mark = [this] {
        const QString t = note_->text().trimmed();
        emit eventNote(t.isEmpty() ? tr("mark") : t);
        note_->clear();
    };
    connect(mark_, &QAction::triggered, this, mark);
    connect(note_, &QLineEdit::returnPressed, this, mark);
    setState(app::SessionState::Idle);
}

void RunToolbar::setState(app::SessionState s) {
    using S = app::SessionState;
    const bool active = s == S::Starting || s == S::Running || s == S::Paused || s == S::Stopping;
    start_->setEnabled(!active);
    pause_->setEnabled(s == S::Running || s == S::Paused);
    stop_->setEnabled(s == S::Starting || s == S::Running || s == S::Paused);
    mark_->setEnabled(s == S::Running || s == S::Paused);
    paused_ = s == S::Paused;
    pause_->setText(paused_ ? tr("Resume") : tr("Pause"));
    pause_->setIcon(style()->standardIcon(paused_ ? QStyle::SP_MediaPlay : QStyle::SP_MediaPause));
    QString text = QString::fromLatin1(app::toString(s));
    QString color = s == S::Running ? QStringLiteral("#009e73")
                    : s == S::Faulted ? QStringLiteral("#d55e00")
                    : s == S::Paused  ? QStringLiteral("#e69f00")
                                      : QStringLiteral("gray");
    state_->setText(QStringLiteral("<b style='color:%1'>%2</b>").arg(color, text));
}

void RunToolbar::setProgress(double t_s, double duration_s) {
    time_->setText(QStringLiteral("%1 / %2").arg(mmss(t_s), mmss(duration_s)));
    progress_->setValue(std::isfinite(duration_s) && duration_s > 0 ? int(std::min(1.0, t_s / duration_s) * 1000) : 0);
}

} // namespace sma::gui
