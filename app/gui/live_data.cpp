#include "app/gui/live_data.h"

#include <cmath>
#include <iterator>
#include <limits>

namespace sma::gui {

LiveData::LiveData(QObject* parent)
    : QObject(parent),
      measured_({"V_cmd_V", "V_T_V", "V_sma_V", "R_meas_ohm", "delta_meas_mm"}),
      estimates_({"T_est_C", "sigma_est_MPa", "xi_est", "xiS_est", "delta_est_mm", "delta_sd_mm", "R_pred_ohm",
                  "innov_ohm", "nis", "V_sma_V", "delta_onboard_mm", "T_onboard_C", "sigma_onboard_MPa"}) {}

void LiveData::clear(const ui::Retention& retention) {
    measured_.setRetention(retention);
    estimates_.setRetention(retention);
    events_.clear();
}

void LiveData::addMeasured(const dev::RigBlockPtr& block) {
    if (!block) return;
    for (const auto& s : block->samples) {
        const double v[] = {s.V_cmd_V, s.V_T_V, s.V_sma_V, s.R_meas_ohm, s.delta_meas_mm};
        measured_.append(s.t_s, v);
    }
}

void LiveData::addEstimates(const app::EstimateBlockPtr& block) {
    if (!block) return;
    for (std::size_t i = 0; i < block->estimates.size() && i < block->samples.size(); ++i) {
        const auto& e = block->estimates[i];
        const auto& s = block->samples[i];
        // No measurement, no innovation: a gap in the innovation/NIS view rather than a line at 0.
        const bool measured = std::isfinite(s.R_meas_ohm);
        constexpr double nan = std::numeric_limits<double>::quiet_NaN();
        const double v[] = {e.T_C,         e.sigma_MPa,  e.xi,        e.xiS, e.delta_mm,
                            e.delta_sd_mm, e.R_pred_ohm, measured ? e.innov_ohm : nan, measured ? e.nis : nan,
                            s.V_sma_V,     s.onboard.delta_mm, s.onboard.T_C, s.onboard.sigma_MPa};
        estimates_.append(s.t_s, v);
    }
}

void LiveData::addRecordingRows(const Recording& rec, std::size_t from, std::size_t to) {
    const auto* t = rec.column("t_s");
    if (!t) return;
    auto col = [&](const char* name) { return rec.column(name); };
    const std::vector<double>* m[] = {col("V_cmd_V"), col("V_T_V"), col("V_sma_V"), col("R_meas_ohm"),
                                      col("delta_meas_mm")};
    const std::vector<double>* e[] = {col("T_est_C"),     col("sigma_est_MPa"), col("xi_est"),    col("xiS_est"),
                                      col("delta_est_mm"), col("delta_sd_mm"),  col("R_pred_ohm"), col("innov_ohm"),
                                      col("nis_1"),        col("V_sma_V"),       col("delta_onboard_mm"),
                                      col("T_onboard_C"),  col("sigma_onboard_MPa")};
    const bool haveEstimates = e[0] != nullptr;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    constexpr int nm = int(sizeof(m) / sizeof(m[0])), ne = int(sizeof(e) / sizeof(e[0]));
    double mv[nm], ev[ne];
    to = std::min(to, t->size());
    for (std::size_t r = from; r < to; ++r) {
        for (int i = 0; i < nm; ++i) mv[i] = m[i] ? (*m[i])[r] : nan;
        measured_.append((*t)[r], mv);
        if (haveEstimates) {
            for (int i = 0; i < ne; ++i) ev[i] = e[i] ? (*e[i])[r] : nan;
            if (!std::isfinite(mv[3])) ev[7] = ev[8] = nan; // innovation and NIS need a measured R
            estimates_.append((*t)[r], ev);
        }
    }
}

void LiveData::setRecordingEvents(const Recording& rec) {
    events_.clear();
    for (const auto& e : rec.events)
        if (std::isfinite(e.t_s)) events_.add(e.t_s, QString::fromStdString(e.text));
}

} // namespace sma::gui
