#pragma once
// Plays a recorded CSV (core/io recording format: t_s, V_cmd_V, V_T_V, V_sma_V,
// R_meas_ohm, delta_meas_mm) as a live rig, at ×1…×100 speed or stepwise, so
// the app, the filters and the tests can rerun a real experiment. The file is
// read off the GUI thread; set-points are refused (the recording decides).
#include <QTimer>

#include <future>
#include <memory>
#include <string>

#include "devices/rig/live_rig.h"
#include "io/recording_data.h"

namespace sma::dev {

class ReplayRig : public LiveRig {
    Q_OBJECT
public:
    explicit ReplayRig(std::string path, double speed = 1.0, double R0_ohm = 5.0, QObject* parent = nullptr);
    ~ReplayRig() override;

    QString description() const override;
    RigState state() const override { return state_; }
    double speed() const { return speed_; }
    std::size_t position() const { return next_; } // rows played so far
    std::size_t rows() const { return rec_ ? rec_->rows() : 0; }

public slots:
    void start() override;
    void stop() override;
    void emergencyStop() override { stop(); }
    void setDriveVoltage(double V) override;
    void setSpeed(double speed);     // 1…100; clamped
    void setStepping(bool stepping); // true: rows come only from step()
    void step(int rows = 1);

signals:
    void finished(); // the last row was played

private:
    void onTick();
    void emitRows(std::size_t end);
    void setState(RigState s);

    std::string path_;
    double speed_;
    double R0_ohm_;
    bool stepping_ = false;
    RigState state_ = RigState::Idle;
    QTimer* timer_;
    std::future<std::shared_ptr<const Recording>> loading_;
    std::shared_ptr<const Recording> rec_;
    const std::vector<double>* cols_[6] = {};
    const std::vector<double>* rVar_ = nullptr; // R_var_ohm2, when recorded
    const std::vector<double>* truth_[6] = {};  // a simulation's truth columns, when recorded: replayed as the plant's truth
    // The DAQ board's own estimate, when recorded (delta_onboard_mm, T_onboard_C, sigma_onboard_MPa,
    // onboard_step_us): replayed as RigSample::onboard, so --filter onboard replays it too.
    const std::vector<double>* onboard_[4] = {nullptr, nullptr, nullptr, nullptr};
    std::size_t next_ = 0;
    double playStartWall_s_ = 0.0, playStartT_s_ = 0.0;
};

} // namespace sma::dev
