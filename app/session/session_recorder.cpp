#include "app/session/session_recorder.h"

#include <limits>

#include "app/session/recording_columns.h"

namespace sma::app {

namespace {
std::vector<std::string> columns(bool withTruth, bool withControl) {
    std::vector<std::string> c = sessionColumns(withTruth);
    if (withControl) c.insert(c.end(), controlColumns().begin(), controlColumns().end());
    return c;
}
} // namespace

SessionRecorder::SessionRecorder(const std::string& path, const RecordingMetadata& metadata, bool withTruth,
                                 bool withControl)
    : writer_(path, metadata, columns(withTruth, withControl)), withTruth_(withTruth), withControl_(withControl),
      controlAt_(sessionColumns(withTruth).size()), row_(columns(withTruth, withControl).size()) {}

void SessionRecorder::append(const dev::RigSample& s, const est::Estimate* e, bool haveSeq) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    double* r = row_.data();
    r[0] = s.t_s;
    r[1] = s.V_cmd_V;
    r[2] = s.V_T_V;
    r[3] = s.V_sma_V;
    r[4] = s.R_meas_ohm;
    r[5] = s.delta_meas_mm;
    r[6] = s.T_est_C;
    if (e) {
        const double v[] = {e->T_C,      e->sigma_MPa,  e->xi,        e->xiS, e->delta_mm, e->delta_sd_mm,
                            e->R_pred_ohm, e->innov_ohm, e->nis,      e->P_T, e->P_sigma, double(e->zone)};
        for (int i = 0; i < 12; ++i) r[7 + i] = v[i];
    } else {
        for (int i = 0; i < 12; ++i) r[7 + i] = nan;
    }
    r[19] = haveSeq ? double(s.seq) : nan;
    r[20] = s.R_var_ohm2;
    const dev::OnboardEstimate& o = s.onboard;
    const double ob[] = {o.delta_mm, o.T_C, o.sigma_MPa, o.step_us};
    for (int i = 0; i < 4; ++i) r[21 + i] = ob[i];
    if (withTruth_) {
        const dev::PlantTruth& t = s.truth;
        const double v[] = {t.T_C, t.sigma_MPa, t.xi, t.xiS, t.R_ohm, t.delta_mm};
        double* tr = r + sessionColumns().size();  // the truth follows the session's own columns
        for (int i = 0; i < 6; ++i) tr[i] = v[i];
    }
    if (withControl_) {
        double* c = r + controlAt_;
        c[0] = s.delta_ref_mm;
        c[1] = s.u_ctrl_V;
        c[2] = s.ctrl_mode;
    }
    writer_.appendRow(row_.data(), row_.size());
    lastT_ = s.t_s;
    lastVcmd_ = s.V_cmd_V;
}

void SessionRecorder::event(double t_s, const std::string& text) { writer_.appendEvent(t_s, text); }

bool SessionRecorder::closeWithZeroRow() {
    if (!writer_.isOpen() || (writer_.rowsWritten() > 0 && lastVcmd_ == 0.0)) return false;
    dev::RigSample z;
    z.t_s = lastTime_s();
    z.V_cmd_V = z.V_T_V = z.V_sma_V = 0.0;
    z.R_meas_ohm = z.delta_meas_mm = z.T_est_C = std::numeric_limits<double>::quiet_NaN();
    event(z.t_s, "output set to 0 V; the stream had ended, so the row below records the command only");
    append(z, nullptr, false);
    return true;
}

} // namespace sma::app
