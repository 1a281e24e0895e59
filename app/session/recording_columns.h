#pragma once
// The columns of a live session's recording (docs/recording-format.md): the measured rig
// channels in the core format, the rig interlock's own temperature estimate, the filter's
// estimates (the same names `smasense-cli estimate --out` writes) and the device sample
// number (gaps prove loss).
#include <string>
#include <vector>

namespace sma::app {

// t_s, V_cmd_V, V_T_V, V_sma_V, R_meas_ohm, delta_meas_mm
inline constexpr int kMeasuredColumns = 6;
const std::vector<std::string>& sessionColumns();
// The simulated plant's truth columns, appended after the session columns when recorded.
const std::vector<std::string>& truthColumns();
std::vector<std::string> sessionColumns(bool withTruth);
// Closed-loop control runs (issue 23): delta_ref_mm, u_ctrl_V, ctrl_mode, after all the others.
const std::vector<std::string>& controlColumns();
// Index of the first estimate column (T_est_C).
inline constexpr int kFirstEstimateColumn = kMeasuredColumns + 1;

} // namespace sma::app
