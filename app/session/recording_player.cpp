#include "app/session/recording_player.h"

#include <algorithm>
#include <cmath>

#include "app/session/recording_export.h"
#include "io/recording_reader.h"

namespace sma::app {

RecordingPlayer::RecordingPlayer(QObject* parent) : QObject(parent) {
    timer_.setInterval(20);
    connect(&timer_, &QTimer::timeout, this, &RecordingPlayer::onTick);
    wall_.start();
}

bool RecordingPlayer::open(const QString& path, QString* error) {
    try {
        auto r = std::make_shared<Recording>(readRecording(path.toStdString()));
        requireColumns(*r, {"t_s"}, path.toStdString());
        if (r->rows() == 0) throw std::runtime_error(path.toStdString() + ": the recording has no samples");
        close();
        rec_ = std::move(r);
        t_ = rec_->column("t_s");
        path_ = path;
        next_ = 0;
        pos_ = startTime();
        loopOn_ = false;
        emit opened(path);
        emit rowsReset();
        emit positionChanged(pos_);
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

void RecordingPlayer::close() {
    pause();
    rec_.reset();
    t_ = nullptr;
    next_ = 0;
}

double RecordingPlayer::timeOf(std::size_t row) const { return t_ && row < t_->size() ? (*t_)[row] : 0.0; }
double RecordingPlayer::startTime() const { return t_ && !t_->empty() ? t_->front() : 0.0; }
double RecordingPlayer::endTime() const { return t_ && !t_->empty() ? t_->back() : 0.0; }

std::size_t RecordingPlayer::rowAtOrAfter(double t) const {
    if (!t_) return 0;
    return std::size_t(std::lower_bound(t_->begin(), t_->end(), t) - t_->begin());
}

void RecordingPlayer::setSpeed(double x) {
    speed_ = std::clamp(std::isfinite(x) ? x : 1.0, kMinSpeed, kMaxSpeed);
    playWall0_ = wall_.nsecsElapsed() / 1e9;
    playT0_ = pos_;
}

void RecordingPlayer::play() {
    if (!rec_ || timer_.isActive()) return;
    if (next_ >= rec_->rows()) seek(loopOn_ ? loopA_ : startTime()); // from the start again
    playWall0_ = wall_.nsecsElapsed() / 1e9;
    playT0_ = pos_;
    timer_.start();
    emit playingChanged(true);
}

void RecordingPlayer::pause() {
    if (!timer_.isActive()) return;
    timer_.stop();
    emit playingChanged(false);
}

void RecordingPlayer::togglePlay() {
    if (isPlaying()) pause();
    else play();
}

void RecordingPlayer::revealTo(std::size_t end) {
    if (!rec_) return;
    end = std::min(end, rec_->rows());
    if (end > next_) {
        const std::size_t from = next_;
        next_ = end;
        pos_ = timeOf(end - 1);
        emit rowsRevealed(from, end);
        emit positionChanged(pos_);
    }
}

void RecordingPlayer::step(int rows) {
    if (!rec_ || rows <= 0) return;
    pause();
    revealTo(next_ + std::size_t(rows));
}

void RecordingPlayer::seek(double t_s) {
    if (!rec_) return;
    const std::size_t end = std::min(rec_->rows(), rowAtOrAfter(t_s) + 1);
    if (end < next_) {
        next_ = 0;
        emit rowsReset();
    }
    revealTo(end);
    pos_ = timeOf(next_ ? next_ - 1 : 0);
    playWall0_ = wall_.nsecsElapsed() / 1e9;
    playT0_ = pos_;
    emit positionChanged(pos_);
}

void RecordingPlayer::setLoop(double a, double b) {
    if (!(b > a)) return;
    loopOn_ = true;
    loopA_ = a;
    loopB_ = b;
}

void RecordingPlayer::clearLoop() { loopOn_ = false; }

void RecordingPlayer::onTick() {
    if (!rec_) return;
    const double due = playT0_ + (wall_.nsecsElapsed() / 1e9 - playWall0_) * speed_;
    if (loopOn_ && due > loopB_) {
        seek(loopA_);
        return;
    }
    revealTo(std::size_t(std::upper_bound(t_->begin(), t_->end(), due) - t_->begin()));
    if (next_ >= rec_->rows()) {
        pause();
        emit endReached();
    }
}

std::size_t RecordingPlayer::exportRange(const QString& outPath, double a, double b) const {
    if (!rec_) return 0;
    return exportRecordingRange(*rec_, outPath.toStdString(), a, b);
}

} // namespace sma::app
