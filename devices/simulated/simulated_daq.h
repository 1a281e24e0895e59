#pragma once
// The default device: the thesis rig in process. The plant simulator (core/sim)
// with its own "true" parameter set (which may differ from the filter's) is
// heated through the simulated analog chain (DAQ output × gain 4 = V_T across
// wire + R0, thesis 7.2), and the DAQ channels are made the way the hardware
// makes them: ÷2 dividers (7.4), laser 25 mm/V (4.1), noise on each channel,
// optional 10-bit quantization, and the firmware's averaging of n conversions per
// channel (fw_oversample.h: n from the rate, each conversion with its own noise and
// rounding, the mean reported to 0.1 count), unless simulation.adc_averaging is off. The clock runs in real time (× speed) for
// demos or as fast as possible for tests; samples carry the simulated time.
#include <QTimer>

#include <memory>

#include "devices/daq/daq_device.h"
#include "devices/rig/rig_config.h"
#include "devices/rig/signal_conditioner.h"
#include "sim/gaussian_noise.h"
#include "sim/plant_simulator.h"

namespace sma::dev {

class SimulatedDaq : public DaqDevice {
    Q_OBJECT
public:
    // Throws std::runtime_error when the parameter set cannot be loaded.
    explicit SimulatedDaq(const RigConfig& config, QObject* parent = nullptr);
    ~SimulatedDaq() override;
    QString portName() const override { return QStringLiteral("simulated"); }
    double simulatedTime_s() const { return t_s_; }
    const PlantSample& truth() const { return truth_; } // the plant at the last sample

    static constexpr double kLaserRestVoltage_V = 3.0; // sensor output at the start position

public slots:
    void open() override;
    void close() override;
    void startStreaming(double rateHz) override;
    void stopStreaming() override;
    void setOutput(double fraction) override;
    void setOutputLimit(double fraction) override;
    void acknowledge(std::uint64_t seq) override;

public:
    // Batch runs (runSimulatedRig, `smasense-cli evaluate --chain rig`): streams with no timer, in
    // lock step with acknowledge() alone, so it runs in any thread with no event loop. Everything
    // else is the live device. Requires realTime false.
    void startLockStep(double rateHz);

private:
    void onTick();
    void beginStream(double rateHz);
    void produce(int n);
    RawSample makeSample();
    // One channel's reading: the mean of n conversions (n = 1: one conversion, integer counts).
    double channel(double volts, double divider, double noiseSd, int n);

    RigConfig config_;
    SignalConditioner scale_;
    std::unique_ptr<PlantSimulator> plant_;
    GaussianNoise noise_;
    QTimer* timer_;
    bool open_ = false, streaming_ = false;
    double rateHz_ = 100.0;
    double output_ = 0.0, limit_ = 1.0;
    double driveV_T_ = 0.0;  // the supply's output now (it follows output_ through the drive's RC)
    double t_s_ = 0.0;
    std::uint64_t streamSamples_ = 0; // samples since startStreaming(): t_s_ = simStart_s_ + n / rate
    std::uint64_t seq_ = 0;
    std::uint64_t acked_ = 0;      // as fast as possible: at most kLead samples ahead of the consumer
    double lastAck_s_ = 0.0;
    static constexpr int kBlock = 5, kLead = 2 * kBlock;
    double wallStart_s_ = 0.0, simStart_s_ = 0.0;
    PlantSample truth_{};
};

} // namespace sma::dev
