#include "devices/replay/replay_rig.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "devices/common/host_clock.h"
#include "io/recording_format.h"
#include "io/recording_reader.h"

namespace sma::dev {

ReplayRig::ReplayRig(std::string path, double speed, double R0_ohm, QObject* parent)
    : LiveRig(parent), path_(std::move(path)), speed_(std::clamp(speed, 0.1, 100.0)), R0_ohm_(R0_ohm),
      timer_(new QTimer(this)) {
    registerDeviceMetaTypes();
    qRegisterMetaType<RigState>();
    timer_->setInterval(10);
    connect(timer_, &QTimer::timeout, this, &ReplayRig::onTick);
}

ReplayRig::~ReplayRig() {
    if (loading_.valid()) loading_.wait();
}

QString ReplayRig::description() const {
    return QStringLiteral("replay of %1 (x%2%3)")
        .arg(QString::fromStdString(path_))
        .arg(speed_)
        .arg(stepping_ ? QStringLiteral(", stepwise") : QString());
}

void ReplayRig::setState(RigState s) {
    if (s == state_) return;
    state_ = s;
    emit stateChanged(s);
}

void ReplayRig::start() {
    if (state_ == RigState::Starting || state_ == RigState::Running) return;
    setState(RigState::Starting);
    next_ = 0;
    const std::string path = path_;
    loading_ = std::async(std::launch::async, [path] {
        auto r = std::make_shared<Recording>(readRecording(path));
        requireColumns(*r, {"t_s", "V_T_V", "V_sma_V", "delta_meas_mm"}, path);
        return std::shared_ptr<const Recording>(std::move(r));
    });
    timer_->start();
}

void ReplayRig::stop() {
    timer_->stop();
    if (state_ == RigState::Idle) return;
    setState(RigState::Idle);
    emit stopped();
}

void ReplayRig::setDriveVoltage(double V) {
    emit limitApplied(V, std::numeric_limits<double>::quiet_NaN(),
                      QStringLiteral("replay: the recorded voltage is played back, set-points are ignored"));
}

void ReplayRig::setSpeed(double speed) {
    speed_ = std::clamp(std::isfinite(speed) ? speed : 1.0, 0.1, 100.0);
    if (rec_ && next_ < rec_->rows()) { // continue from here at the new speed
        playStartWall_s_ = hostTime_s();
        playStartT_s_ = next_ > 0 ? (*cols_[0])[next_ - 1] : (*cols_[0])[0];
    }
}

void ReplayRig::setStepping(bool stepping) {
    stepping_ = stepping;
    if (!stepping) setSpeed(speed_);
}

void ReplayRig::step(int rows) {
    if (!rec_ || state_ != RigState::Running || rows <= 0) return;
    emitRows(std::min(rec_->rows(), next_ + std::size_t(rows)));
}

void ReplayRig::onTick() {
    if (state_ == RigState::Starting) {
        if (loading_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
        try {
            rec_ = loading_.get();
        } catch (const std::exception& e) {
            timer_->stop();
            setState(RigState::Faulted);
            emit fault(DeviceFault{QStringLiteral("Replay"), QString::fromStdString(path_), FaultKind::OpenFailed,
                                   QString::fromStdString(e.what()), 0.0, true});
            return;
        }
        static const char* names[6] = {"t_s", "V_cmd_V", "V_T_V", "V_sma_V", "R_meas_ohm", "delta_meas_mm"};
        for (int i = 0; i < 6; ++i) cols_[i] = rec_->column(names[i]);
        rVar_ = rec_->column("R_var_ohm2");
        for (std::size_t i = 0; i < recording_columns::truth.size(); ++i)
            truth_[i] = rec_->column(recording_columns::truth[i]);
        static const char* onboard[4] = {"delta_onboard_mm", "T_onboard_C", "sigma_onboard_MPa", "onboard_step_us"};
        for (int i = 0; i < 4; ++i) onboard_[i] = rec_->column(onboard[i]);
        playStartWall_s_ = hostTime_s();
        playStartT_s_ = rec_->rows() ? (*cols_[0])[0] : 0.0;
        setState(RigState::Running);
        emit started(description());
        // What the reader repaired (a last line cut off by a crash, dropped) is said, not only
        // to a console nobody reads.
        for (const auto& w : rec_->warnings) emit notice(QStringLiteral("replay: ") + QString::fromStdString(w));
    }
    if (state_ != RigState::Running || stepping_) return;
    const double due = playStartT_s_ + (hostTime_s() - playStartWall_s_) * speed_;
    std::size_t end = next_;
    const auto& t = *cols_[0];
    while (end < t.size() && t[end] <= due) ++end;
    emitRows(end);
}

void ReplayRig::emitRows(std::size_t end) {
    if (end > next_) {
        auto block = std::make_shared<RigSampleBlock>();
        block->samples.reserve(end - next_);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (std::size_t i = next_; i < end; ++i) {
            RigSample s;
            s.seq = i;
            s.t_s = (*cols_[0])[i];
            s.V_T_V = (*cols_[2])[i];
            s.V_sma_V = (*cols_[3])[i];
            s.V_cmd_V = cols_[1] ? (*cols_[1])[i] : s.V_T_V;
            if (cols_[4]) {
                s.R_meas_ohm = (*cols_[4])[i];
            } else { // (4.2) from the recorded voltages
                const double d = s.V_T_V - s.V_sma_V;
                s.R_meas_ohm = d > 0 ? s.V_sma_V / d * R0_ohm_ : nan;
            }
            s.delta_meas_mm = (*cols_[5])[i];
            if (rVar_) s.R_var_ohm2 = (*rVar_)[i];
            if (truth_[0]) {
                PlantTruth& truth = s.truth;
                double* to[6] = {&truth.T_C, &truth.sigma_MPa, &truth.xi, &truth.xiS, &truth.R_ohm, &truth.delta_mm};
                for (int c = 0; c < 6; ++c) *to[c] = truth_[c] ? (*truth_[c])[i] : nan;
            }
            if (onboard_[0]) s.onboard.delta_mm = (*onboard_[0])[i];
            if (onboard_[1]) s.onboard.T_C = (*onboard_[1])[i];
            if (onboard_[2]) s.onboard.sigma_MPa = (*onboard_[2])[i];
            if (onboard_[3]) s.onboard.step_us = (*onboard_[3])[i];
            s.T_est_C = nan;
            block->samples.push_back(s);
        }
        block->link.frames = end;
        next_ = end;
        emit samples(block);
    }
    if (rec_ && next_ >= rec_->rows()) {
        timer_->stop();
        setState(RigState::Idle);
        emit finished();
        emit stopped();
    }
}

} // namespace sma::dev
