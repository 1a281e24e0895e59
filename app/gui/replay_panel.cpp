#include "app/gui/replay_panel.h"
#include "app/gui/recording_warnings.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QShortcut>
#include <QSlider>

#include "app/session/recording_player.h"

namespace sma::gui {

ReplayPanel::ReplayPanel(app::RecordingPlayer* player, QWidget* parent) : QWidget(parent), player_(player) {
    file_ = new QLabel(tr("no recording open (File ▸ Open recording)"), this);
    play_ = new QPushButton(tr("Play"), this);
    play_->setToolTip(tr("Play / pause (Space)"));
    step_ = new QPushButton(tr("Step ▸"), this);
    step_->setToolTip(tr("One sample forward (→)"));
    speed_ = new QComboBox(this);
    for (double x : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) speed_->addItem(QStringLiteral("×%1").arg(x), x);
    speed_->setCurrentIndex(3);
    seek_ = new QSlider(Qt::Horizontal, this);
    seek_->setRange(0, 10000);
    pos_ = new QLabel(QStringLiteral("–"), this);
    pos_->setMinimumWidth(130);
    loop_ = new QCheckBox(tr("Loop"), this);
    loopStart_ = new QDoubleSpinBox(this);
    loopEnd_ = new QDoubleSpinBox(this);
    for (auto* s : {loopStart_, loopEnd_}) {
        s->setDecimals(3);
        s->setSuffix(tr(" s"));
        s->setRange(0, 1e6);
    }
    export_ = new QPushButton(tr("Export range…"), this);
    export_->setToolTip(tr("Write the rows between the two times (the loop range) to a new recording"));

    auto* g = new QGridLayout(this);
    g->addWidget(file_, 0, 0, 1, 8);
    g->addWidget(play_, 1, 0);
    g->addWidget(step_, 1, 1);
    g->addWidget(speed_, 1, 2);
    g->addWidget(seek_, 1, 3, 1, 4);
    g->addWidget(pos_, 1, 7);
    g->addWidget(loop_, 2, 0);
    g->addWidget(new QLabel(tr("from"), this), 2, 1);
    g->addWidget(loopStart_, 2, 2);
    g->addWidget(new QLabel(tr("to"), this), 2, 3);
    g->addWidget(loopEnd_, 2, 4);
    g->addWidget(export_, 2, 5);
    g->setColumnStretch(6, 1);

    auto* space = new QShortcut(QKeySequence(Qt::Key_Space), this);
    space->setContext(Qt::WindowShortcut);
    auto* right = new QShortcut(QKeySequence(Qt::Key_Right), this);
    right->setContext(Qt::WindowShortcut);
    connect(space, &QShortcut::activated, player_, &app::RecordingPlayer::togglePlay);
    connect(right, &QShortcut::activated, player_, [this] { player_->step(1); });
    connect(play_, &QPushButton::clicked, player_, &app::RecordingPlayer::togglePlay);
    connect(step_, &QPushButton::clicked, player_, [this] { player_->step(1); });
    connect(speed_, &QComboBox::currentIndexChanged, this, [this] { player_->setSpeed(speed_->currentData().toDouble()); });
    connect(seek_, &QSlider::sliderMoved, this, [this](int v) {
        const double t = player_->startTime() + (player_->endTime() - player_->startTime()) * v / 10000.0;
        seeking_ = true;
        player_->seek(t);
        seeking_ = false;
    });
    connect(loop_, &QCheckBox::toggled, this, &ReplayPanel::applyLoop);
    connect(loopStart_, &QDoubleSpinBox::valueChanged, this, &ReplayPanel::applyLoop);
    connect(loopEnd_, &QDoubleSpinBox::valueChanged, this, &ReplayPanel::applyLoop);
    connect(export_, &QPushButton::clicked, this, &ReplayPanel::exportRange);
    connect(player_, &app::RecordingPlayer::opened, this, &ReplayPanel::onOpened);
    connect(player_, &app::RecordingPlayer::positionChanged, this, &ReplayPanel::onPosition);
    connect(player_, &app::RecordingPlayer::playingChanged, this,
            [this](bool on) { play_->setText(on ? tr("Pause") : tr("Play")); });
    setEnabled(false);
}

void ReplayPanel::onOpened() {
    setEnabled(true);
    showWithWarnings(file_,
                     tr("%1 — %2 rows, %3 … %4 s")
                         .arg(player_->path())
                         .arg(player_->recording()->rows())
                         .arg(player_->startTime(), 0, 'f', 2)
                         .arg(player_->endTime(), 0, 'f', 2),
                     player_->recording()->warnings);
    for (auto* s : {loopStart_, loopEnd_}) s->setRange(player_->startTime(), player_->endTime());
    loopStart_->setValue(player_->startTime());
    loopEnd_->setValue(player_->endTime());
    loop_->setChecked(false);
}

void ReplayPanel::onPosition(double t) {
    pos_->setText(tr("%1 / %2 s").arg(t, 0, 'f', 3).arg(player_->endTime(), 0, 'f', 1));
    const double span = player_->endTime() - player_->startTime();
    if (!seeking_ && span > 0) {
        QSignalBlocker b(seek_);
        seek_->setValue(int((t - player_->startTime()) / span * 10000));
    }
}

void ReplayPanel::applyLoop() {
    if (loop_->isChecked() && loopEnd_->value() > loopStart_->value()) player_->setLoop(loopStart_->value(), loopEnd_->value());
    else player_->clearLoop();
}

void ReplayPanel::exportRange() {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export range"),
                                                      QFileInfo(player_->path()).completeBaseName() + QStringLiteral("-range.csv"),
                                                      tr("Recordings (*.csv)"));
    if (path.isEmpty()) return;
    try {
        const std::size_t n = player_->exportRange(path, loopStart_->value(), loopEnd_->value());
        emit message(tr("%1 rows written to %2").arg(n).arg(path));
    } catch (const std::exception& e) {
        emit message(QString::fromStdString(e.what()));
    }
}

} // namespace sma::gui
