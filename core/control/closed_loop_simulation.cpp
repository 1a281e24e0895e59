#include "control/closed_loop_simulation.h"

#include <algorithm>
#include <deque>
#include <cmath>
#include <limits>

#include "model/wire_deviation.h"
#include "sim/gaussian_noise.h"
#include "sim/plant_simulator.h"

namespace sma::ctrl {

std::vector<ClosedLoopRow> simulateClosedLoop(const MaterialParams& params, SystemKind system, const ModelAdjust& wire,
                                              const Waveform& setpoint_mm, const ControlGains& gains, Feedback fb,
                                              const ClosedLoopSimOptions& o) {
    const SmaModel model(params, system);
    SteadyStateOptions so;
    so.maxVoltage_V = o.maxVoltage_V;
    so.maxTemperature_C = o.maxTemperature_C;
    auto map = std::make_shared<const SteadyStateMap>(model, so);
    std::unique_ptr<est::Estimator> e;
    // The laser loop runs the filter too when the feed-forward adapts, so it is the same
    // controller as the self-sensed one but for its feedback.
    const bool adaptive = fb == Feedback::Laser && gains.feedForwardAdapt > 0;
    if (fb == Feedback::Estimate || o.observe || adaptive)
        e = est::makeEstimator(o.filter, params, system, est::EstimatorSettings{o.q, o.r, false});
    ClosedLoop loop(setpoint_mm, map, gains, fb, std::move(e));

    PlantSimulator plant(SmaModel(deviated(params, system, wire), system));
    plant.reset();
    plant.advance(0.0, 0.0);
    GaussianNoise noise(o.seed);
    std::vector<ClosedLoopRow> rows;
    const long n = long(std::ceil(setpoint_mm.duration_s() / o.dt_s));
    rows.reserve(std::size_t(n) + 1);
    double applied = 0.0, next = 0.0;
    for (long k = 0; k <= n; ++k) {
        const double t = double(k) * o.dt_s;
        if (k > 0) plant.advance(o.dt_s, applied);
        const PlantSample s = plant.sample();
        ControlInput in;
        in.t_s = t;
        in.V_sma_V = applied;
        // Below the rig's sensing current there is no R (4.2): NaN, a time update only.
        in.R_meas_ohm = applied > 0.05 ? s.R_ohm + noise(o.noiseR_ohm) : std::numeric_limits<double>::quiet_NaN();
        in.delta_meas_mm = s.delta_mm + noise(o.noiseLaser_mm);
        const ControlOutput& out = loop.step(in, t, o.maxVoltage_V);
        rows.push_back({t, out.delta_ref_mm, s.delta_mm, out.delta_fb_mm, applied, s.T, out.mode, NAN, NAN, NAN});
        if (const est::Estimate* es = loop.estimate()) {
            rows.back().delta_est_mm = es->delta_mm;
            rows.back().delta_sd_mm = es->delta_sd_mm;
            if (std::isfinite(in.R_meas_ohm) && es->nis > 0) rows.back().nis = es->nis;
        }
        next = out.u_V;
        if ((k + 1) % o.blockSamples == 0) applied = next;  // the block's set-point, from its last sample
    }
    return rows;
}

namespace {
// [begin, end) stretches where the set-point stands (changes of more than 1 µm start a new one).
std::vector<std::pair<std::size_t, std::size_t>> levels(const std::vector<ClosedLoopRow>& r) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    std::size_t b = 0;
    for (std::size_t i = 1; i <= r.size(); ++i)
        if (i == r.size() || std::abs(r[i].delta_ref_mm - r[i - 1].delta_ref_mm) > 1e-3) {
            if (i - b > 100) out.emplace_back(b, i);
            b = i;
        }
    return out;
}


// The 2 % settling of one step (docs/control.md, "Settling"): the index from which the true
// displacement, averaged over a centred 1 s window (which removes the ripple the R noise puts on
// the loop at the block rate), stays within the band around the step's final value (its mean over
// the level's last 5 s). The band is 2 % of the step, or twice the sd of that averaged
// displacement over the last 5 s where the loop's slow wander is larger: the figure is then the
// time to reach the level the loop holds, not whether noise exceeds 2 % of a small step.
// Returns e when it never settles (a level shorter than 10 s cannot be scored).
std::size_t settlingIndex(const std::vector<ClosedLoopRow>& r, std::size_t b, std::size_t e, double size) {
    constexpr std::size_t half = 50, tail = 500;  // 0.5 s either side, the last 5 s (at 100 Hz)
    if (e - b < 2 * tail) return e;
    std::vector<double> avg(e - b);
    double sum = 0.0;
    std::size_t lo = b, hi = b;  // the window [lo, hi)
    for (std::size_t i = b; i < e; ++i) {
        // The window stays inside the level: the next step's rise is not this one's ripple.
        const std::size_t wantHi = std::min(e, i + half + 1), wantLo = i > b + half ? i - half : b;
        for (; hi < wantHi; ++hi) sum += r[hi].delta_true_mm;
        for (; lo < wantLo; ++lo) sum -= r[lo].delta_true_mm;
        avg[i - b] = sum / double(hi - lo);
    }
    double fin = 0.0, var = 0.0;
    for (std::size_t i = avg.size() - tail; i < avg.size(); ++i) fin += avg[i] / double(tail);
    for (std::size_t i = avg.size() - tail; i < avg.size(); ++i) var += (avg[i] - fin) * (avg[i] - fin) / double(tail);
    const double band = std::max(0.02 * size, 2.0 * std::sqrt(var));
    std::size_t settled = e;
    for (std::size_t i = e; i-- > b;) {
        if (std::abs(avg[i - b] - fin) > band) break;
        settled = i;
    }
    return settled;
}

// The scored samples' sums: the true error and its split into the feedback's and the loop's parts.
struct ErrorSums {
    double true2 = 0, fb2 = 0, loop2 = 0, cross = 0;
    long n = 0, nFb = 0;
    void add(const ClosedLoopRow& r, double ref) {
        true2 += std::pow(r.delta_true_mm - ref, 2);
        ++n;
        if (!std::isfinite(r.delta_fb_mm)) return;
        const double fb = r.delta_fb_mm - r.delta_true_mm, loop = ref - r.delta_fb_mm;
        fb2 += fb * fb, loop2 += loop * loop, cross += fb * loop;
        ++nFb;
    }
    void into(TrackingFigures& f) const {
        f.rms_mm = n ? std::sqrt(true2 / double(n)) : NAN;
        if (!nFb) return;
        f.fbErr_rms_mm = std::sqrt(fb2 / double(nFb));
        f.loopErr_rms_mm = std::sqrt(loop2 / double(nFb));
        f.corr = fb2 > 0 && loop2 > 0 ? cross / std::sqrt(fb2 * loop2) : NAN;
    }
};
} // namespace

TrackingFigures trackingFigures(const std::vector<ClosedLoopRow>& rows, bool steps) {
    TrackingFigures f;
    for (const auto& r : rows) {
        f.maxU_V = std::max(f.maxU_V, r.u_V);
        f.fellBack |= r.mode == ControlMode::Fallback;
    }
    ErrorSums sums;
    if (!steps) {
        for (const auto& r : rows)
            if (r.t_s >= 10.0 && r.mode != ControlMode::Ended) sums.add(r, r.delta_ref_mm);
        sums.into(f);
        f.settle_s = NAN;
        return f;
    }
    double from = 0.0;
    for (const auto& [b, e] : levels(rows)) {
        const double ref = rows[b].delta_ref_mm, size = std::abs(ref - from);
        const double up = ref >= from ? 1.0 : -1.0;
        const std::size_t settled = settlingIndex(rows, b, e, size);
        for (std::size_t i = b; i < e; ++i) f.overshoot_mm = std::max(f.overshoot_mm, up * (rows[i].delta_true_mm - ref));
        if (settled >= e) f.settle_s = NAN;
        else if (!std::isnan(f.settle_s)) f.settle_s = std::max(f.settle_s, rows[settled].t_s - rows[b].t_s);
        // After it settled; a step that never settles is scored over its last 10 s.
        std::size_t from_i = settled;
        if (settled >= e) from_i = e > b + 1000 ? e - 1000 : b;
        for (std::size_t i = from_i; i < e; ++i) sums.add(rows[i], ref);
        from = ref;
    }
    sums.into(f);
    return f;
}

ObserverFigures observerFigures(const std::vector<ClosedLoopRow>& rows, double hold_s) {
    constexpr std::size_t window = 200;
    ObserverFigures f;
    std::deque<double> nis, level;  // the window's NIS; the window means of the last hold_s
    std::deque<double> levelT;
    double sum = 0.0, err2 = 0.0;
    long n = 0, inside = 0;
    for (const auto& r : rows) {
        if (std::isfinite(r.nis)) {
            nis.push_back(r.nis);
            sum += r.nis;
            if (nis.size() > window) sum -= nis.front(), nis.pop_front();
        }
        if (nis.size() >= window / 2) {  // ControlHealth reads "high" from half a window on
            level.push_back(sum / double(nis.size()));
            levelT.push_back(r.t_s);
            while (r.t_s - levelT.front() > hold_s) level.pop_front(), levelT.pop_front();
            if (r.t_s - levelT.front() >= hold_s - 1e-9)
                f.nisHeld = std::max(f.nisHeld, *std::min_element(level.begin(), level.end()));
        }
        if (r.t_s > 5.0 && std::isfinite(r.delta_est_mm)) {
            const double e = r.delta_est_mm - r.delta_true_mm;
            err2 += e * e;
            inside += std::abs(e) <= 2.0 * r.delta_sd_mm;
            ++n;
        }
    }
    if (n) f.estRms_mm = std::sqrt(err2 / double(n)), f.within2sd = double(inside) / double(n);
    return f;
}

} // namespace sma::ctrl
