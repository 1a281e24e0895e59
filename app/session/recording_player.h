#pragma once
// Replays a recording into the live views: play / pause at x0.1 ... x100, step sample by
// sample, seek, loop a time range, and export the selected range. Unlike the devices'
// ReplayRig (a rig for the session: filters rerun on it live), this player only reveals
// the recorded rows - measured channels and the estimates recorded with them - so
// seeking backwards is instant: rowsReset() then the rows up to the new position.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>

#include <memory>

#include "io/recording_data.h"

namespace sma::app {

class RecordingPlayer : public QObject {
    Q_OBJECT
public:
    explicit RecordingPlayer(QObject* parent = nullptr);

    bool open(const QString& path, QString* error = nullptr); // reads the whole file
    void close();
    std::shared_ptr<const Recording> recording() const { return rec_; }
    QString path() const { return path_; }
    bool isOpen() const { return bool(rec_); }

    double startTime() const;
    double endTime() const;
    double position() const { return pos_; }       // time of the last revealed row
    std::size_t revealedRows() const { return next_; }
    double speed() const { return speed_; }
    bool isPlaying() const { return timer_.isActive(); }
    bool hasLoop() const { return loopOn_; }
    double loopStart() const { return loopA_; }
    double loopEnd() const { return loopB_; }

    static constexpr double kMinSpeed = 0.1, kMaxSpeed = 100.0;

public slots:
    void setSpeed(double x);
    void play();
    void pause();
    void togglePlay();
    void step(int rows = 1);
    void seek(double t_s);
    void setLoop(double a_s, double b_s);
    void clearLoop();

public:
    // Rows in [a, b] (the loop range, or everything) to a new recording.
    std::size_t exportRange(const QString& outPath, double a_s, double b_s) const;

signals:
    void opened(QString path);
    void rowsReset();                                 // forget everything shown
    void rowsRevealed(std::size_t from, std::size_t to); // rows [from, to) are now visible
    void positionChanged(double t_s);
    void playingChanged(bool playing);
    void endReached();

private:
    void onTick();
    void revealTo(std::size_t end);
    double timeOf(std::size_t row) const;
    std::size_t rowAtOrAfter(double t) const;

    std::shared_ptr<const Recording> rec_;
    const std::vector<double>* t_ = nullptr;
    QString path_;
    std::size_t next_ = 0;
    double pos_ = 0.0;
    double speed_ = 1.0;
    QTimer timer_;
    QElapsedTimer wall_;
    double playWall0_ = 0.0, playT0_ = 0.0;
    bool loopOn_ = false;
    double loopA_ = 0.0, loopB_ = 0.0;
};

} // namespace sma::app
