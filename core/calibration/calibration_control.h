#pragma once
// What a caller (the CLI's progress bar, a GUI panel) hands a long calibration: a progress
// callback and a cancel flag. The workflows are pure functions; this is their only side channel.
//  * onProgress is never called concurrently, but it may be called from a worker thread: a GUI
//    must marshal to its own thread (e.g. a queued signal) and must not block for long.
//  * cancel is polled between objective evaluations and every few hundred samples inside one;
//    a cancelled workflow throws CalibrationCancelled and leaves no output behind.
#include <atomic>
#include <cmath>
#include <cstddef>
#include <functional>
#include <stdexcept>

namespace sma::cal {

struct CalibrationProgress {
    double fraction = 0;      // of the work done, 0..1 (an estimate for iterative fits)
    int step = 0;             // heat fit: Nelder-Mead iteration (over all stages); q sweep: grid points finished
    int stage = 0, stages = 0; // heat fit: stage (1-based) of how many; the last is the accurate one,
                               // and the objective may jump from one stage to the next (new sub-step)
    int evaluations = 0;      // heat fit: objective evaluations; q sweep: filter runs finished
    double objective = NAN;   // heat fit: best objective 4.4 of the stage so far, mm; q sweep: RMSE of the point just done, mm
    double q = NAN;           // q sweep: the process noise of the point just finished
    std::size_t index = 0;    // q sweep: its index in the grid
};

using ProgressFn = std::function<void(const CalibrationProgress&)>;

struct CalibrationCancelled : std::runtime_error {
    CalibrationCancelled() : std::runtime_error("calibration cancelled") {}
};

struct CalibrationControl {
    ProgressFn onProgress;                     // may be empty
    const std::atomic<bool>* cancel = nullptr; // may be null; set *cancel = true to stop

    bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
    void throwIfCancelled() const {
        if (cancelled()) throw CalibrationCancelled();
    }
    void report(const CalibrationProgress& p) const {
        if (onProgress) onProgress(p);
    }
};

} // namespace sma::cal
