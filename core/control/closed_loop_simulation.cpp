#include "control/closed_loop_simulation.h"

#include <algorithm>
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
    if (fb == Feedback::Estimate) e = est::makeEstimator(o.filter, params, system, est::EstimatorSettings{o.q, o.r, false});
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
        rows.push_back({t, out.delta_ref_mm, s.delta_mm, out.delta_fb_mm, applied, s.T, out.mode});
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
} // namespace

TrackingFigures trackingFigures(const std::vector<ClosedLoopRow>& rows, bool steps) {
    TrackingFigures f;
    for (const auto& r : rows) {
        f.maxU_V = std::max(f.maxU_V, r.u_V);
        f.fellBack |= r.mode == ControlMode::Fallback;
    }
    double sum = 0.0;
    long count = 0;
    if (!steps) {
        for (const auto& r : rows)
            if (r.t_s >= 10.0 && r.mode != ControlMode::Ended) sum += std::pow(r.delta_true_mm - r.delta_ref_mm, 2), ++count;
        f.rms_mm = count ? std::sqrt(sum / double(count)) : NAN;
        f.settle_s = NAN;
        return f;
    }
    double from = 0.0;
    for (const auto& [b, e] : levels(rows)) {
        const double ref = rows[b].delta_ref_mm, size = std::abs(ref - from);
        const double up = ref >= from ? 1.0 : -1.0;
        std::size_t settled = e;  // the first sample from which it stays inside 2 % of the step
        for (std::size_t i = e; i-- > b;) {
            if (std::abs(rows[i].delta_true_mm - ref) > 0.02 * size) break;
            settled = i;
        }
        for (std::size_t i = b; i < e; ++i) f.overshoot_mm = std::max(f.overshoot_mm, up * (rows[i].delta_true_mm - ref));
        if (settled >= e) f.settle_s = NAN;
        else if (!std::isnan(f.settle_s)) f.settle_s = std::max(f.settle_s, rows[settled].t_s - rows[b].t_s);
        // After it settled; a step that never settles is scored over its last 10 s.
        std::size_t from_i = settled;
        if (settled >= e) from_i = e > b + 1000 ? e - 1000 : b;
        for (std::size_t i = from_i; i < e; ++i) sum += std::pow(rows[i].delta_true_mm - ref, 2), ++count;
        from = ref;
    }
    f.rms_mm = count ? std::sqrt(sum / double(count)) : NAN;
    return f;
}

} // namespace sma::ctrl
