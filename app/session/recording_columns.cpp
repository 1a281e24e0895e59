#include "app/session/recording_columns.h"

namespace sma::app {

const std::vector<std::string>& sessionColumns() {
    static const std::vector<std::string> c{
        "t_s",         "V_cmd_V",       "V_T_V",  "V_sma_V", "R_meas_ohm",  "delta_meas_mm", "T_interlock_C",
        "T_est_C",     "sigma_est_MPa", "xi_est", "xiS_est", "delta_est_mm", "delta_sd_mm",  "R_pred_ohm",
        "innov_ohm",   "nis_1",         "P_T_C2", "P_sigma_MPa2", "zone_est", "seq",
        "R_var_ohm2",
        // The DAQ board's own EKF (issue 22; NaN when it runs none).
        "delta_onboard_mm", "T_onboard_C", "sigma_onboard_MPa", "onboard_step_us"};
    return c;
}

const std::vector<std::string>& truthColumns() {
    // The names `smasense-cli simulate` writes, so every reader scores both alike.
    static const std::vector<std::string> c{"T_true_C",   "sigma_true_MPa", "xi_true",
                                            "xiS_true",   "R_true_ohm",     "delta_true_mm"};
    return c;
}

const std::vector<std::string>& controlColumns() {
    static const std::vector<std::string> c{"delta_ref_mm", "u_ctrl_V", "ctrl_mode"};
    return c;
}

std::vector<std::string> sessionColumns(bool withTruth) {
    std::vector<std::string> c = sessionColumns();
    if (withTruth) c.insert(c.end(), truthColumns().begin(), truthColumns().end());
    return c;
}

} // namespace sma::app
