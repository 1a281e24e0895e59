#pragma once
// One memory soak: the whole main window on the simulated rig at --speed for --hours of
// recorded (program) time, with every live view open. Prints the resident memory (VmRSS)
// at the start and at every recorded hour with the sample counts, the filter's backlog and
// the live tables' rows, then the verdict - peak RSS and the growth after hour 1 (least
// squares over the hourly readings, MB per recorded hour) against their budgets - and
// quits: exit 0 when both hold, 1 when not, 2 when the run itself failed.
#include <QObject>
#include <QString>

#include <vector>

#include "bench/soak/soak_options.h"

namespace sma::gui {
class MainWindow;
}

namespace sma::bench {

class SoakRun : public QObject {
    Q_OBJECT
public:
    SoakRun(gui::MainWindow* window, const SoakOptions& options, const QString& sessionDir);
    void begin();

private:
    void poll();
    void printHour(int hour);
    void finish();
    void fail(const QString& why);

    gui::MainWindow* w_;
    SoakOptions o_;
    QString dir_;
    std::vector<double> hourly_MB_; // [0] at the start, [k] at recorded hour k
    double peak_MB_ = 0;
    int nextHour_ = 1;
    bool done_ = false;
};

// The growth per hour after hour 1: the least-squares slope of hourly_MB[1..]; NaN with
// fewer than two readings from hour 1 on.
double growthAfterFirstHour_MB_per_h(const std::vector<double>& hourly_MB);

} // namespace sma::bench
