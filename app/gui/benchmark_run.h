#pragma once
// `smasense --benchmark`: the whole window on the simulated rig at a given sample rate
// with every view open, for a given wall time; prints the frame time p99, the event-loop
// latency (how late the 30 Hz frame tick fired, p99 and max), samples lost between device
// and filter, and the resident memory, as one JSON line, and exits 0 when the issue's
// targets hold (real time: frame p99 < 33 ms, latency p99 < 50 ms; always: nothing lost,
// peak memory < 400 MB). The machine must not be busy with other work.
// With --speed it runs accelerated (an 8-hour session at 100 Hz: --benchmark-rate 100
// --speed 200 --benchmark-seconds 144).
#include <QObject>

#include "app/gui/command_line.h"

namespace sma::gui {

class MainWindow;

class BenchmarkRun : public QObject {
    Q_OBJECT
public:
    BenchmarkRun(MainWindow* window, const CommandLine& options);
    void begin();

private:
    void report();
    MainWindow* window_;
    CommandLine options_;
    double peakRss_MB_ = 0;
};

double residentMemory_MB(); // VmRSS of this process

} // namespace sma::gui
