// The displacement controller in core (issue 23): the heat-only PID's limits and anti-windup,
// the steady-state inverse, the set-point profiles, the health fallback, and a step on a
// matched wire against the plant simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "control/closed_loop.h"
#include "control/closed_loop_simulation.h"
#include "control/control_gains.h"
#include "control/gain_tuning.h"
#include "control/heat_only_pid.h"
#include "control/setpoint_profile.h"
#include "control/steady_state_map.h"
#include "model/material_params.h"
#include "model/wire_deviation.h"

using namespace sma;
using namespace sma::ctrl;

namespace {
const SteadyStateMap& springMap() {
    static const SteadyStateMap m(SmaModel(loadParams("thesis-table-3.1"), SystemKind::Spring), SteadyStateOptions{7.0});
    return m;
}
} // namespace

TEST(HeatOnlyPid, NeverLeavesZeroToUmaxAndDoesNotWindUp) {
    ControlGains g;
    g.Kp_V_per_mm = 5;
    g.Ki_V_per_mm_s = 20;
    g.Kd_V_s_per_mm = 1;
    HeatOnlyPid pid(g);
    double u = 0;
    // Far above the set-point for 30 s: pinned at 0 V, never below.
    for (int k = 0; k < 3000; ++k) {
        u = pid.update(0.01, 0.0, 3.0 + 0.1 * std::sin(k * 0.3), 1.0, 6.0);
        ASSERT_GE(u, 0.0);
        ASSERT_LE(u, 6.0);
    }
    EXPECT_EQ(u, 0.0);
    // Far below it: pinned at u_max, never above; the integrator stays within the range.
    for (int k = 0; k < 3000; ++k) {
        u = pid.update(0.01, 3.0, 0.0, 1.0, 6.0);
        ASSERT_LE(u, 6.0);
    }
    EXPECT_EQ(u, 6.0);
    EXPECT_LE(pid.integral_V(), 6.0);
    // The error changes sign: the output leaves the ceiling within a few samples (no windup).
    int k = 0;
    for (; k < 100 && u >= 6.0; ++k) u = pid.update(0.01, 3.0, 3.2, 1.0, 6.0);
    EXPECT_LT(k, 10);
    // A ceiling that drops (a current limit) is obeyed at once.
    EXPECT_LE(pid.update(0.01, 3.0, 0.0, 1.0, 2.5), 2.5);
    EXPECT_EQ(pid.update(0.01, 3.0, 0.0, 1.0, NAN), 0.0);
}

TEST(SteadyStateMap, InvertsBothBranchesAndKnowsTheStroke) {
    const SteadyStateMap& m = springMap();
    EXPECT_GT(m.stroke_mm(), 3.0);
    EXPECT_LT(m.stroke_mm(), 4.5);
    for (double d : {0.5, 1.0, 2.0, 3.0}) {
        const double Vh = m.voltageFor(d, true), Vc = m.voltageFor(d, false);
        EXPECT_NEAR(m.displacementAt(Vh, true), d, 0.05) << d;
        EXPECT_NEAR(m.displacementAt(Vc, false), d, 0.05) << d;
        EXPECT_GT(Vh, Vc + 0.3) << "the hysteresis: heating needs more than holding on the way down, at " << d;
    }
    EXPECT_LE(m.voltageFor(100.0, true), m.topVoltage_V());
}

// The learned-wire feed-forward (decision 70): the set's map, told h x1.3 and +5 C, predicts
// the steady voltage of a map built on that wire itself, on both branches, where the identity
// adjustment (the set's own voltage) is far off (printed: 17-19 % short, adapted within 0.7 %).
TEST(SteadyStateMap, AnAdaptedVoltageMatchesTheSteadyStateOfTheWireItLearned) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    ModelAdjust wire;
    wire.hScale = 1.3;
    wire.dTtr_C = 5.0;
    const SteadyStateMap& set = springMap();
    const SteadyStateMap other(SmaModel(deviated(p, SystemKind::Spring, wire), SystemKind::Spring), SteadyStateOptions{7.0});
    for (bool rising : {true, false})
        for (double f : {0.25, 0.5, 0.75}) {
            const double d = f * set.stroke_mm(), truth = other.voltageFor(d, rising);
            SCOPED_TRACE(testing::Message() << (rising ? "heating" : "cooling") << " at " << f << " of the stroke");
            const double plain = set.voltageFor(d, rising) / truth - 1.0, adapted = set.voltageFor(d, rising, 1.3, 5.0) / truth - 1.0;
            std::printf("%s at %.2f of the stroke: the set's voltage %+.3f, adapted %+.4f of the wire's\n",
                        rising ? "heating" : "cooling", f, plain, adapted);
            EXPECT_GT(std::abs(plain), 0.07);
            EXPECT_NEAR(adapted, 0.0, 0.02);
        }
    EXPECT_EQ(set.voltageFor(1.0, true, 1.0, 0.0), set.voltageFor(1.0, true));
    // L(T): none at ambient, rising with T, proportional to T - T_amb beyond the table.
    EXPECT_EQ(set.steadyLoss_W(20.0), 0.0);
    EXPECT_LT(set.steadyLoss_W(60.0), set.steadyLoss_W(90.0));
    EXPECT_NEAR(set.steadyLoss_W(400.0) / set.steadyLoss_W(300.0), (400.0 - 26.0) / (300.0 - 26.0), 1e-9);
}

TEST(SetpointProfile, BuiltinsResolveOnTheStrokeAndAreValidated) {
    EXPECT_EQ(builtinSetpointNames(),
              (std::vector<std::string>{"setpoint-sine-0.05Hz", "setpoint-staircase", "setpoint-steps"}));
    const SetpointProfile steps = loadSetpoint("setpoint-steps");
    const Waveform w = steps.resolve(4.0);
    EXPECT_DOUBLE_EQ(w.voltage(10.0), 1.0);
    EXPECT_DOUBLE_EQ(w.voltage(30.0), 2.0);
    EXPECT_DOUBLE_EQ(w.voltage(50.0), 3.0);
    EXPECT_TRUE(steps.problems(4.0).empty());
    const Waveform sine = loadSetpoint("setpoint-sine-0.05Hz").resolve(4.0);
    EXPECT_NEAR(sine.voltage(5.0), 3.0, 1e-9);  // mid-stroke + 1 mm
    // In mm beyond the stroke: named with its value and time.
    json::Value v = json::parse(R"({"type":"constant","name":"far","level_mm":5,"duration_s":10})");
    const auto p = SetpointProfile::fromJson(v).problems(3.8);
    ASSERT_EQ(p.size(), 1u);
    EXPECT_NE(p[0].find("far"), std::string::npos);
    EXPECT_NE(p[0].find("beyond the reachable stroke of 3.8 mm"), std::string::npos) << p[0];
    // Volts are not displacements.
    EXPECT_THROW(SetpointProfile::fromJson(json::parse(R"({"type":"constant","level_V":5,"duration_s":10})")),
                 WaveformError);
    EXPECT_THROW(loadSetpoint("nope"), WaveformError);
}

TEST(ControlGains, RoundTripAndNamedErrors) {
    ControlGains g;
    g.Kp_V_per_mm = 1.25;
    EXPECT_EQ(ControlGains::fromJson(g.toJson()).Kp_V_per_mm, 1.25);
    try {
        ControlGains::fromJson(json::parse(R"({"Kp_V_per_mm": -1})"), "g.json");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("g.json.Kp_V_per_mm (-1)"), std::string::npos) << e.what();
    }
    EXPECT_THROW(ControlGains::fromJson(json::parse(R"({"Kq": 1})")), std::invalid_argument);
}

TEST(ClosedLoopSim, StepOnAMatchedSpringWireSettles) {
    const MaterialParams p = loadParams("thesis-table-3.1");
    const Waveform sp = loadSetpoint("setpoint-steps").resolve(springMap().stroke_mm());
    ClosedLoopSimOptions o;
    const auto rows = simulateClosedLoop(p, SystemKind::Spring, {}, sp, ControlGains{}, Feedback::Estimate, o);
    const TrackingFigures f = trackingFigures(rows, true);
    std::printf("selfsense: rms %.4f mm, overshoot %.4f mm, settle %.2f s, max u %.2f V\n", f.rms_mm, f.overshoot_mm,
                f.settle_s, f.maxU_V);
    const auto lz = simulateClosedLoop(p, SystemKind::Spring, {}, sp, ControlGains{}, Feedback::Laser, o);
    const TrackingFigures fl = trackingFigures(lz, true);
    std::printf("laser: rms %.4f mm, overshoot %.4f mm, settle %.2f s\n", fl.rms_mm, fl.overshoot_mm, fl.settle_s);
    EXPECT_TRUE(std::isfinite(f.settle_s));
    EXPECT_LE(f.rms_mm, 0.05);
    EXPECT_LE(f.maxU_V, o.maxVoltage_V);
}

namespace {
// A stand-in estimator whose estimate is a function of time (delta, its sd and NIS), for the loop's
// reactions to what an estimator reports.
struct Scripted {
    double delta_mm, sd_mm, nis;
};
class ScriptedEstimate : public est::Estimator {
public:
    ScriptedEstimate(std::string name, std::function<Scripted(double)> f) : name_(std::move(name)), f_(std::move(f)) {}
    std::string name() const override { return name_; }
    void reset() override {}
    const est::Estimate& step(const est::Sample& s) override {
        const Scripted v = f_(s.t_s);
        e_.t_s = s.t_s;
        e_.delta_mm = v.delta_mm;
        e_.delta_sd_mm = v.sd_mm;
        e_.nis = v.nis;
        return e_;
    }

private:
    std::string name_;
    std::function<Scripted(double)> f_;
    est::Estimate e_;
};
// Innovations that turn inconsistent at t = 5 s (NIS 20: the model no longer fits).
std::unique_ptr<est::Estimator> turningBad() {
    return std::make_unique<ScriptedEstimate>("turning-bad",
                                              [](double t) { return Scripted{1.0, 0.01, t < 5.0 ? 1.0 : 20.0}; });
}
} // namespace

namespace {
// turningBad() in the loop at this NIS limit: 0 V from 1.9-2.1 s after NIS first reads "high".
void unhealthyFallsBack(double nisLimit) {
    auto map = std::make_shared<const SteadyStateMap>(springMap());
    ControlGains g;
    g.nisLimit = nisLimit;
    g.referenceRate_mm_per_s = 0;  // the set-point at once: heating from the first sample
    ClosedLoop loop(Waveform::constant(2.0, 30.0), map, g, Feedback::Estimate, turningBad());
    double highSince = NAN, zeroAt = NAN;
    ControlHealth probe(1.0, 2.0, nisLimit);  // the same rule, to see when NIS first reads "high"
    for (int k = 0; k < 2000; ++k) {
        const double t = k * 0.01;
        ControlInput in{t, 5.0, 20.0, NAN, 0.0};
        const ControlOutput& out = loop.step(in, t, 7.0);
        est::Estimate e;
        e.t_s = t;
        e.nis = t < 5.0 ? 1.0 : 20.0;
        e.delta_sd_mm = 0.01;
        probe.update(e, true);
        if (std::isnan(highSince) && probe.nisHigh()) highSince = t;
        if (t < 5.0) {
            ASSERT_GT(out.u_V, 0.0) << "heating while the estimate is healthy, t = " << t;
        }
        if (std::isnan(zeroAt) && out.u_V == 0.0) zeroAt = t;
        if (std::isfinite(zeroAt)) {
            ASSERT_EQ(out.u_V, 0.0) << "it holds 0 V once fallen back, t = " << t;
        }
    }
    ASSERT_TRUE(std::isfinite(highSince));
    ASSERT_TRUE(std::isfinite(zeroAt));
    EXPECT_GT(zeroAt - highSince, 1.9);
    EXPECT_LE(zeroAt - highSince, 2.1);
    EXPECT_EQ(loop.last().mode, ControlMode::Fallback);
    const std::string ev = loop.takeEvent();
    EXPECT_NE(ev.find("NIS high"), std::string::npos) << ev;
    EXPECT_TRUE(loop.takeEvent().empty()) << "reported once";
}
} // namespace

// Both NIS limits: the default (2) and 0, the NIS monitor's 95 % bound.
TEST(ClosedLoop, AnUnhealthyEstimateFallsBackToZeroVoltsWithinTwoPointOneSeconds) {
    for (const double nisLimit : {ControlGains{}.nisLimit, 0.0}) {
        SCOPED_TRACE(nisLimit);
        unhealthyFallsBack(nisLimit);
    }
}

TEST(ClosedLoopSim, TheEstimateFollowsABeamHeldInsideTheTransformation) {
    // The beam on the sine set-point, laser feedback (so the trajectory does not depend on the
    // estimate), a selfsense filter observing: the loop holds the wire inside the transformation
    // and the net power changes sign every few blocks. The plant's wire then pauses and starts a
    // fresh segment whenever it resumes; the filter once resumed the old segment and ran ahead
    // (0.61 mm RMS off after 5 s, the likelihood moved to a hypothesis 11 degC too cold;
    // docs/decisions.md, 49).
    const MaterialParams p = loadParams("thesis-table-3.1");
    const SteadyStateMap map(SmaModel(p, SystemKind::Beam), SteadyStateOptions{7.0});
    ControlGains g;  // the beam's gains file before decision 61 (Ki 0.049 there now 0.2): the trajectory this pins
    g.Kp_V_per_mm = 0.29;
    g.Ki_V_per_mm_s = 0.049;
    g.Kd_V_s_per_mm = 0.042;
    g.referenceRate_mm_per_s = 2.0;
    g.bandLimit_mm = 4.0;
    ClosedLoopSimOptions o;
    o.seed = 21;
    o.observe = true;
    const Waveform sp = loadSetpoint("setpoint-sine-0.05Hz").resolve(map.stroke_mm());
    const auto rows = simulateClosedLoop(p, SystemKind::Beam, {}, sp, g, Feedback::Laser, o);
    const ObserverFigures f = observerFigures(rows);
    EXPECT_LT(f.estRms_mm, 0.1);  // measured 0.034 mm (0.61 resuming the old segment)
    EXPECT_GT(f.within2sd, 0.9);  // measured 1.00 (0.49)
}

namespace {
// The open loop (the feed-forward alone) on the beam's sine: the largest change of u between
// two samples, and u 5 s after the first reversal (at 5 s the set-point turns down).
struct ReversalFigures {
    double maxJump_V = 0, uAfter_V = NAN, refAfter_mm = NAN;
};
ReversalFigures feedForwardAtTheReversal(double branchBlend_mm, const std::shared_ptr<const SteadyStateMap>& map) {
    ControlGains g;
    g.referenceRate_mm_per_s = 2.0;
    g.branchBlend_mm = branchBlend_mm;
    ClosedLoop loop(loadSetpoint("setpoint-sine-0.05Hz").resolve(map->stroke_mm()), map, g, Feedback::None);
    ReversalFigures f;
    double last = NAN;
    for (int k = 0; k <= 1000; ++k) {
        const double t = k * 0.01;
        const ControlOutput& out = loop.step(ControlInput{t, 0.0, NAN, NAN, 0.0}, t, 7.0);
        if (t > 4.0 && std::isfinite(last)) f.maxJump_V = std::max(f.maxJump_V, std::abs(out.u_V - last));
        last = out.u_V;
        if (k == 1000) f.uAfter_V = out.u_V, f.refAfter_mm = out.delta_ref_mm;
    }
    return f;
}
} // namespace

TEST(ClosedLoop, TheFeedForwardBlendsIntoTheOtherBranchOverTheSetpointsTravel) {
    // Decision 54: at a reversal the feed-forward moves from the heating to the cooling branch
    // over branch_blend_mm of the set-point's travel, not at once (the beam: 2.08 -> 1.73 V).
    const MaterialParams p = loadParams("thesis-table-3.1");
    auto map = std::make_shared<const SteadyStateMap>(SmaModel(p, SystemKind::Beam), SteadyStateOptions{7.0});
    const ReversalFigures atOnce = feedForwardAtTheReversal(0.0, map);
    const ReversalFigures blended = feedForwardAtTheReversal(0.5, map);
    std::printf("largest step of u after 4 s: at once %.3f V, blended %.4f V\n", atOnce.maxJump_V, blended.maxJump_V);
    EXPECT_GT(atOnce.maxJump_V, 0.2) << "the branch switch at once";
    EXPECT_LT(blended.maxJump_V, 0.05) << "blended over 0.5 mm";
    // 5 s after the reversal the set-point has come down by 1 mm: both on the cooling branch.
    ASSERT_LT(blended.refAfter_mm, map->stroke_mm() / 2 + 0.5);
    EXPECT_NEAR(blended.uAfter_V, map->voltageFor(blended.refAfter_mm, false), 1e-9);
    EXPECT_NEAR(atOnce.uAfter_V, blended.uAfter_V, 1e-9);
    EXPECT_THROW(ControlGains::fromJson(json::parse(R"({"branch_blend_mm": -1})")), std::invalid_argument);
}

TEST(ClosedLoopSim, TheTrueErrorSplitsIntoTheFeedbacksAndTheLoopsParts) {
    // control-targets' fb_err_mm and loop_err_mm: over rms_mm's samples the true error is the sum
    // of the feedback's error and the loop's, so rms^2 = fb^2 + loop^2 + 2 corr fb loop.
    const MaterialParams p = loadParams("thesis-table-3.1");
    const Waveform sp = loadSetpoint("setpoint-steps").resolve(springMap().stroke_mm());
    ClosedLoopSimOptions o;
    o.seed = 3;
    const auto rows = simulateClosedLoop(p, SystemKind::Spring, {1, 1, 5, 0, 1}, sp, ControlGains{}, Feedback::Estimate, o);
    for (const bool steps : {true, false}) {  // the steps' windows, and the tracking window (after 10 s)
        const TrackingFigures f = trackingFigures(rows, steps);
        ASSERT_TRUE(std::isfinite(f.fbErr_rms_mm) && std::isfinite(f.loopErr_rms_mm) && std::isfinite(f.corr));
        EXPECT_GT(f.fbErr_rms_mm, 0.0);
        EXPECT_NEAR(f.rms_mm * f.rms_mm,
                    f.fbErr_rms_mm * f.fbErr_rms_mm + f.loopErr_rms_mm * f.loopErr_rms_mm +
                        2 * f.corr * f.fbErr_rms_mm * f.loopErr_rms_mm,
                    1e-9);
    }
    const auto open = simulateClosedLoop(p, SystemKind::Spring, {}, sp, ControlGains{}, Feedback::None, o);
    EXPECT_TRUE(std::isnan(trackingFigures(open, true).fbErr_rms_mm)) << "no feedback, no split";
}

TEST(GainTuningReport, TheTargetsCostReportsStepsAndSineApartPerSeed) {
    sma::ctrl::GainTuningResult r;
    r.report.resize(2);
    r.reportSeeds = {11, 12};
    auto rows = sma::ctrl::reportRows(r);
    ASSERT_EQ(rows.size(), 3u);  // the steps cost: the tuning seeds' mean, then one row per seed
    EXPECT_EQ(rows[0].label, "tuning seeds (mean)");
    EXPECT_EQ(rows[2].label, "report seed 12");
    r.targetsCost = true;
    r.reportSine.resize(2);
    r.reportSine[1].rms_mm = 0.042;
    r.reportSeeds = {22, 23};
    rows = sma::ctrl::reportRows(r);
    ASSERT_EQ(rows.size(), 6u);
    EXPECT_EQ(rows[1].label, "tuning seed, sine");
    EXPECT_FALSE(rows[1].steps);
    EXPECT_EQ(rows[4].label, "report seed 23, steps");
    EXPECT_TRUE(rows[4].steps);
    EXPECT_EQ(rows[5].label, "report seed 23, sine");
    EXPECT_DOUBLE_EQ(rows[5].figures.rms_mm, 0.042);
}

namespace {
// An estimator that has learned a wire losing 30 % more heat with its temperatures 5 C higher,
// standing exactly at the set-point (so the PID adds nothing but its first sample).
class LearnedWire : public est::Estimator {
public:
    explicit LearnedWire(double delta_mm) { e_.delta_mm = delta_mm; }
    std::string name() const override { return "learned-wire"; }
    void reset() override {}
    std::vector<std::string> parameterNames() const override { return {"h_scale", "cv_scale", "dTtr_C"}; }
    const est::Estimate& step(const est::Sample& s) override {
        e_.t_s = s.t_s;
        e_.delta_sd_mm = 0.005;
        e_.nis = 1.0;
        e_.nParams = 3;
        e_.params[0] = 1.3;
        e_.params[1] = 0.9;
        e_.params[2] = 5.0;
        return e_;
    }

private:
    est::Estimate e_;
};

// The loop's voltage after 20 s holding 1.9 mm with LearnedWire as feedback (or beside the laser).
double heldVoltage(const ControlGains& g, Feedback fb, const std::shared_ptr<const SteadyStateMap>& map,
                   double* hScale = nullptr) {
    ClosedLoop loop(Waveform::constant(1.9, 40.0), map, g, fb, std::make_unique<LearnedWire>(1.9));
    double u = 0;
    for (int k = 0; k <= 2000; ++k) {
        const double t = k * 0.01;
        u = loop.step(ControlInput{t, u, 20.0, NAN, 1.9}, t, 7.0).u_V;
    }
    if (hScale) *hScale = loop.feedForwardHScale();
    return u;
}
} // namespace

// The adaptive feed-forward (decision 70): with feed_forward_adapt 1 the loop holding a level
// commands the steady voltage of the wire the estimator learned (the map told h x1.3, +5 C),
// with either feedback; with 0 the set's own; feedback none (the open loop) never adapts.
TEST(ClosedLoop, TheFeedForwardTakesTheWireTheEstimatorLearned) {
    auto map = std::make_shared<const SteadyStateMap>(springMap());
    ControlGains g;
    g.referenceRate_mm_per_s = 0;
    g.feedForwardAdaptTau_s = 2.0;
    const double setV = map->voltageFor(1.9, true), learnedV = map->voltageFor(1.9, true, 1.3, 5.0);
    ASSERT_GT(learnedV / setV, 1.07);
    EXPECT_NEAR(heldVoltage(g, Feedback::Estimate, map), setV, 1e-3);
    g.feedForwardAdapt = 1.0;
    double h = 0;
    EXPECT_NEAR(heldVoltage(g, Feedback::Estimate, map, &h), learnedV, 1e-3);
    EXPECT_NEAR(h, 1.3, 1e-3);
    EXPECT_NEAR(heldVoltage(g, Feedback::Laser, map), learnedV, 1e-3);
    EXPECT_NEAR(heldVoltage(g, Feedback::None, map, &h), setV, 1e-3);
    EXPECT_EQ(h, 1.0);
    // Half the weight: half of what was learned.
    g.feedForwardAdapt = 0.5;
    heldVoltage(g, Feedback::Estimate, map, &h);
    EXPECT_NEAR(h, 1.15, 1e-3);
}

namespace {
// An estimate that stands on 1.9 mm until 5 s, then drifts up at 4 um/s with an sd of 0.025 mm:
// its ±2 sd band (0.05 mm) is left at 17.5 s; from 30 s, with the set-point at 2.4 mm, it reads
// the set-point and drifts at 2 um/s (inside the band to the end).
double driftingDelta(double t) { return t < 30.0 ? 1.9 + 0.004 * std::max(0.0, t - 5.0) : 2.4 + 0.002 * (t - 30.0); }
std::unique_ptr<est::Estimator> driftingEstimate() {
    return std::make_unique<ScriptedEstimate>("drifting", [](double t) { return Scripted{driftingDelta(t), 0.025, 1.0}; });
}

struct HoldRun {
    std::vector<double> u;  // the command every 10 ms
};
// The loop on driftingEstimate() (the laser reads the same), 40 s.
HoldRun holdRun(const ControlGains& g, Feedback fb) {
    auto map = std::make_shared<const SteadyStateMap>(springMap());
    // 1.9 mm for 30 s, then 2.4 mm (the set-point at once: g.referenceRate 0).
    const Waveform sp = Waveform::pwl({{0.0, 1.9}, {29.999, 1.9}, {30.0, 2.4}, {40.0, 2.4}}, 40.0);
    ClosedLoop loop(sp, map, g, fb, driftingEstimate());
    HoldRun r;
    for (int k = 0; k < 4000; ++k) {
        const double t = k * 0.01;
        r.u.push_back(loop.step(ControlInput{t, 5.0, 20.0, NAN, driftingDelta(t)}, t, 7.0).u_V);
    }
    return r;
}
} // namespace

// Holding a level (decision 81): with hold_after_s 2 the loop keeps the voltage it reached once
// the set-point has stood for 2 s with the estimate on it (within hold_enter_mm), while the estimate drifts inside its own ±2 sd band (5-17.5 s);
// it resumes the PID, from the held voltage, when the estimate leaves the band, and holds no more
// on that level; the next level is held again 2 s after it began. Without the hold (the default)
// the same loop follows the drift; with the laser as feedback it never holds.
TEST(ClosedLoop, HoldsALevelWhileTheEstimateDriftsInsideItsBand) {
    ControlGains g;
    g.referenceRate_mm_per_s = 0;
    const HoldRun free = holdRun(g, Feedback::Estimate);
    g.holdAfter_s = 2.0;
    const HoldRun held = holdRun(g, Feedback::Estimate);
    const HoldRun laser = holdRun(g, Feedback::Laser);
    auto at = [](const HoldRun& r, double t) { return r.u[std::size_t(std::lround(t * 100))]; };
    // Held from 2 s to the band's edge: the voltage does not move while the estimate drifts.
    for (double t = 2.1; t < 17.0; t += 0.1) ASSERT_DOUBLE_EQ(at(held, t), at(held, 2.1)) << "t = " << t;
    // Without the hold the loop follows the drift: 12 s of 4 um/s is 0.048 mm, Kp 6 and Ki 0.5 take > 0.3 V.
    EXPECT_LT(at(free, 17.0), at(free, 5.0) - 0.3);
    EXPECT_LT(at(laser, 17.0), at(laser, 5.0) - 0.3);
    // Out of the band (17.5 s + the 1 s mean's lag): the PID again, from the held voltage.
    std::size_t released = 0;
    for (std::size_t k = 1700; k < 3000 && !released; ++k)
        if (held.u[k] != held.u[k - 1]) released = k;
    ASSERT_GT(released, 1750u);
    EXPECT_LT(released, 1950u);
    EXPECT_NEAR(held.u[released], held.u[released - 1], 0.01) << "no jump at the release";
    EXPECT_LT(at(held, 29.9), at(held, 2.1) - 0.2) << "it follows the estimate after the release";
    // The next level: the PID at once (it follows the drift), held again from 2 s into it.
    EXPECT_GT(at(held, 30.05), at(held, 29.9) + 0.3);
    EXPECT_LT(at(held, 31.9), at(held, 30.5) - 0.005);
    for (double t = 32.1; t < 40.0; t += 0.1) ASSERT_DOUBLE_EQ(at(held, t), at(held, 32.1)) << "t = " << t;
}
