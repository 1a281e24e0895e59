#pragma once
// The ~30 Hz redraw tick of the live views. Views redraw on frame(), never per sample, so
// the cost of drawing does not grow with the sample rate. The clock measures what each
// frame cost and how late the tick fired (the event loop's latency), for the status bar
// and the headless benchmark.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <vector>

namespace sma::ui {

class FrameClock : public QObject {
    Q_OBJECT
public:
    explicit FrameClock(QObject* parent = nullptr, int interval_ms = 33);
    void start() { timer_.start(); }
    void stop() { timer_.stop(); }
    int interval_ms() const { return timer_.interval(); }

    // Over the frames since the last resetStats(): percentile p in [0, 100] of the frame
    // time (all connected views) and of the tick lateness, in ms.
    double frameTimePercentile_ms(double p) const;
    double latencyPercentile_ms(double p) const;
    double maxLatency_ms() const;
    long long frames() const { return frames_; }
    void resetStats();

signals:
    void frame();

private:
    void onTick();
    QTimer timer_;
    QElapsedTimer clock_;
    qint64 lastTick_ns_ = -1;
    long long frames_ = 0;
    std::vector<double> frameMs_, lateMs_; // bounded ring of the last kKeep frames
    std::size_t next_ = 0;
    static constexpr std::size_t kKeep = 20000;
};

} // namespace sma::ui
