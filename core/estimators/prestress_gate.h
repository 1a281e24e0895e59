#pragma once
// When selfsense's pre-stress hypothesis P may gain weight (selfsense_estimator.h; docs/decisions.md,
// entry 68).
//
// P is N with the initial pre-stress sigma0 free. A shifted sigma0 moves both transformations
// (by dsigma0/C_M and dsigma0/C_A) and the levels a little, and so does a resistivity error, which
// no hypothesis learns: left to its likelihood, P explains a resistivity error by a pre-stress
// (both rho - 2 %, thesis-partial: 0.034 -> 0.223 mm, the inadequacy warning late; entry 63). What
// tells them apart is what the model-inadequacy monitor watches (model_adequacy_monitor.h): the six
// other hypotheses fit a pre-stress wire's R (A copies its onsets by a temperature shift; only the
// displacement is off), while a resistivity or resistance-model error leaves innovations larger than
// predicted, at the levels or in the transformations, or walks a learned parameter off its prior.
// The gate watches the monitor's statistics on the mixture without P (P would fit part of them away):
// while any is near its limit P's weight is held at its prior against N's, and once one has passed
// its limit (the monitor has fired) P stays there for the record.
#include <cstddef>
#include <vector>

namespace sma::est {

class PrestressGate {
public:
    struct Options {
        // Near: the share of each monitor limit above which P is held (1: only when the monitor fires).
        double nearShare = 0.9;
        int nisWindow = 100, levelWindow = 500;     // the monitor's kNisWindow, kLevelWindow
        double nisLimit = 2.2, levelLimit = 1.24;   // the monitor's kNisLimit, kLevelLimit
        double driftLimit = 3.0;                    // the monitor's kPriorSds
        bool latch = true;                          // a statistic past its limit closes the gate for good
        bool waitForLevel = false;                  // held until the level window has filled once
        double maxShift = 1e9, anchorSd = 0.3, maxWalk = 1e9;
    };
    PrestressGate() : PrestressGate(Options{}) {}
    explicit PrestressGate(const Options& o);
    void reset();
    // One measured sample of the mixture without P: its NIS, the zone of its likeliest hypothesis
    // (0 passive, 1 reverse, 2 forward) and its largest learned-parameter deviation in stated sds.
    // shift, shiftSd: P's learned sigma0 shift and its sd, in prior sds.
    void observe(double nis, int zone, double driftSds, double shift, double shiftSd);
    bool open() const { return open_; }  // P may gain weight on the next sample

    double lastShare_[3] = {0, 0, 0};
private:
    struct Ring {
        std::vector<double> v;
        std::size_t next = 0;
        long long seen = 0;
        double sum = 0;
        void reset(int n);
        double push(double x);  // the window's mean once full, else 0
        bool full() const { return seen >= static_cast<long long>(v.size()); }
    };
    Options o_;
    Ring nis_, level_;
    double levelMean_ = 0;
    bool latched_ = false, open_ = false, anchored_ = false;
    double anchor_ = 0;
};

} // namespace sma::est
