#pragma once
// The options of smasense-soak (soak_main.cpp): how long, how fast and what must hold.
#include <QString>

#include <optional>

class QCoreApplication;

namespace sma::bench {

struct SoakOptions {
    double hours = 8.0;          // recorded (program) time
    double speed = 200.0;        // the simulated rig's x real time
    double rate_Hz = 100.0;
    QString filter;              // empty: the window's default (selfsense)
    QString sessionDir;          // empty: a temporary folder, removed at the end
    double maxRss_MB = 400.0;    // issue 20's budget
    // "Flat after the first hour": the live tables' min/max history grows by design about
    // 1 MB per recorded hour at 100 Hz (sample_table.h), so anything above 3 MB/h is growth.
    double maxGrowth_MB_per_h = 3.0;
};

// Parses the command line (--help prints and exits); nullopt: a bad value (printed).
std::optional<SoakOptions> parseSoakOptions(const QCoreApplication& app);

} // namespace sma::bench
