#pragma once
// Whether selfsense's pre-stress hypothesis P may hold weight (selfsense_estimator.h;
// docs/decisions.md, entry 68).
//
// P is N with the initial pre-stress sigma0 free. A shifted sigma0 moves the two transformations by
// dsigma0/C_M and dsigma0/C_A, which the temperature shift cannot copy, so R tells it at the first
// onset. But a resistivity error, which no hypothesis learns, moves the transformations' R too, and
// left to its likelihood P explains it by a pre-stress (both rho - 2 %, thesis-partial: 0.034 ->
// 0.223 mm, the inadequacy warning late; entry 63). Two things tell them apart, and either one shuts
// P out for the rest of the record (its weight to the floor, where no record brings it back):
//  * the model-inadequacy monitor's rules (model_adequacy_monitor.h) on the mixture without P:
//    the six other hypotheses fit a pre-stress wire's R (A copies its onsets by a temperature shift;
//    only the displacement is off: no rule fires on any sigma0 +- 8 MPa record), while a resistivity
//    or resistance-model error leaves innovations larger than predicted or walks a learned
//    parameter off its prior. The gate runs a monitor of its own on that mixture, so P is out at
//    the latest when the session's monitor would warn;
//  * P's own shift, once the record has pinned it (sd below anchorSd of the prior), beyond maxShift
//    prior sds: a resistivity error drives it there while it is still being learned (both rho - 2 %:
//    13-15 MPa and walking; rhoM - 1 %: 15-22), well before the monitor's level window has filled,
//    while a pre-stress error is learned where it is and stays (+8 MPa: 8.3-9.6 once pinned).
#include <vector>

#include "estimators/model_adequacy_monitor.h"

namespace sma::est {

class PrestressGate {
public:
    struct Options {
        double maxShift = 1.2;  // P's shift, prior sds
        double anchorSd = 0.2;  // ... judged once its sd is below this share of the prior's
    };
    // set: the parameter set selfsense runs on (the monitor's stated spreads and temperatures).
    explicit PrestressGate(const MaterialParams& set) : PrestressGate(set, Options{}) {}
    PrestressGate(const MaterialParams& set, const Options& o);
    void reset();
    // One measured sample: the mixture without P as an estimate (its NIS, the zone of its
    // likeliest hypothesis, its learned h, Cv, dTtr, Rs, Ks as params 0-4), fed to the inadequacy
    // monitor itself; P's shift and the shift's sd, in prior sds.
    void observe(const Estimate& withoutP, double shift, double shiftSd);
    bool open() const { return open_; }  // false: P is out for good (until reset)

private:
    Options o_;
    ModelAdequacyMonitor monitor_;
    bool open_ = true;
};

} // namespace sma::est
