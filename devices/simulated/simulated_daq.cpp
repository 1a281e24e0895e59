#include "devices/simulated/simulated_daq.h"

#include <algorithm>
#include <cmath>

#include "devices/common/host_clock.h"
#include "devices/firmware/sma_daq/fw_oversample.h"
#include "model/material_params.h"

namespace sma::dev {

namespace {
std::unique_ptr<PlantSimulator> makePlant(const SimulationConfig& s) {
    // The plant's own "truth" may differ from the filter's set (the case selfsense is for).
    const SystemKind system = parseSystemKind(s.system);
    const MaterialParams p = deviated(s.paramsSet ? *s.paramsSet : loadParams(s.params), system, s.deviation);
    p.validateOrThrow();
    return std::make_unique<PlantSimulator>(SmaModel(p, system), s.substep_s);
}
} // namespace

SimulatedDaq::SimulatedDaq(const RigConfig& config, QObject* parent)
    : DaqDevice(parent), config_(config), scale_(config.conditioning), plant_(makePlant(config.simulation)),
      noise_(config.simulation.seed), timer_(new QTimer(this)) {
    registerDeviceMetaTypes();
    connect(timer_, &QTimer::timeout, this, &SimulatedDaq::onTick);
}

SimulatedDaq::~SimulatedDaq() = default;

void SimulatedDaq::open() {
    plant_->reset();
    plant_->advance(0.0, 0.0);
    driveV_T_ = 0.0;
    truth_ = plant_->sample();
    t_s_ = 0.0;
    seq_ = 0;
    output_ = 0.0;
    open_ = true;
    DaqInfo info;
    info.port = portName();
    const ModelAdjust& dev = config_.simulation.deviation;
    info.identity = QStringLiteral("simulated thesis rig (%1%2, %3%4)")
                        .arg(QString::fromStdString(config_.simulation.paramsSet ? config_.simulation.paramsSet->name
                                                                                 : config_.simulation.params),
                             isNoDeviation(dev) ? QString() : QStringLiteral(" with the wire off by ") + QString::fromStdString(describeDeviation(dev)),
                             QString::fromStdString(config_.simulation.system),
                             (config_.simulation.realTime
                                  ? QStringLiteral(", real time x%1").arg(config_.simulation.speed)
                                  : QStringLiteral(", as fast as possible")) +
                                 (config_.simulation.adcAveraging ? QStringLiteral(", averaged ADC") : QString()));
    info.adcBits = int(std::lround(std::log2(config_.conditioning.adcFullScale_counts)));
    info.hardMaxOutputFraction = 1.0;
    info.rateHz = rateHz_;
    emit opened(info);
}

void SimulatedDaq::close() {
    output_ = 0.0; // heating off first
    streaming_ = false;
    timer_->stop();
    if (open_) {
        open_ = false;
        emit closed();
    }
}

void SimulatedDaq::startStreaming(double rateHz) {
    if (!open_) {
        DeviceFault f{QStringLiteral("DAQ"), portName(), FaultKind::CommandRejected,
                      QStringLiteral("cannot stream: not open"), hostTime_s(), false};
        emit fault(f);
        return;
    }
    beginStream(rateHz);
    // Real time: every 10 ms, produce the samples that became due.
    // As fast as possible: in lock step with the consumer's acknowledge(), never
    // more than kLead samples ahead, so set-points and safety cuts reach the plant
    // within 0.1 s of simulated time; a consumer that never acknowledges still gets
    // a block every 20 ms (the timer).
    // Accelerated real time ticks faster, so each block (and with it the set-point the session
    // sends back after it) spans about 10 ms of simulated time x at most 10: at x50 a 10 ms tick
    // would hold the waveform for 0.5 s of simulated time.
    const int tick_ms = config_.simulation.realTime
                            ? std::clamp(int(std::lround(10.0 / std::max(1.0, config_.simulation.speed))), 1, 10)
                            : 20;
    timer_->setTimerType(tick_ms < 10 ? Qt::PreciseTimer : Qt::CoarseTimer);
    timer_->start(tick_ms);
    emit streamingStarted(rateHz_);
    if (!config_.simulation.realTime) produce(kBlock);
}

void SimulatedDaq::beginStream(double rateHz) {
    rateHz_ = rateHz > 0 ? rateHz : 100.0;
    streaming_ = true;
    wallStart_s_ = hostTime_s();
    simStart_s_ = t_s_;
    acked_ = seq_;
    lastAck_s_ = hostTime_s();
    streamSamples_ = 0;
}

void SimulatedDaq::startLockStep(double rateHz) {
    if (!open_ || config_.simulation.realTime) {
        DeviceFault f{QStringLiteral("DAQ"), portName(), FaultKind::CommandRejected,
                      QStringLiteral("cannot stream in lock step: %1").arg(open_ ? QStringLiteral("real-time rig")
                                                                                 : QStringLiteral("not open")),
                      hostTime_s(), false};
        emit fault(f);
        return;
    }
    beginStream(rateHz);
    emit streamingStarted(rateHz_);
    produce(kBlock);
}

void SimulatedDaq::stopStreaming() {
    output_ = 0.0;
    streaming_ = false;
    timer_->stop();
    emit streamingStopped();
}

void SimulatedDaq::setOutput(double fraction) {
    if (!std::isfinite(fraction)) fraction = 0.0;
    const double want = std::clamp(fraction, 0.0, 1.0);
    output_ = std::min(want, limit_);
    emit outputApplied(output_, output_ < want);
}

void SimulatedDaq::setOutputLimit(double fraction) {
    limit_ = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
    if (output_ > limit_) setOutput(output_);
}

double SimulatedDaq::channel(double volts, double divider, double noiseSd, int n) {
    // What the firmware does (fw_sampler.cpp): n conversions, each with its own noise, summed.
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        double c = scale_.counts(volts + noise_(noiseSd), divider);
        // An ADC reads 0 … full scale − 1; the ideal AVR transfer has its first step at 0.5 LSB
        // (datasheet, "ADC Accuracy Definitions"), i.e. it rounds, which keeps the mean unbiased.
        if (config_.simulation.quantize)
            c = std::clamp(std::floor(c + 0.5), 0.0, config_.conditioning.adcFullScale_counts - 1);
        sum += c;
    }
    if (n == 1) return sum;
    if (!config_.simulation.quantize) return sum / n;
    // The firmware reports the mean in tenths of a count with its integer rounding (a wider
    // simulated ADC than the Uno's 10 bits overflows its 16-bit sum: the same rounding in doubles).
    if (sum <= 65535.0) return smaAdcTenths(std::uint16_t(sum), std::uint8_t(n)) / double(SMA_ADC_TENTHS);
    return std::floor((sum * SMA_ADC_TENTHS + double(n / 2)) / n) / SMA_ADC_TENTHS;
}

RawSample SimulatedDaq::makeSample() {
    const double dt = 1.0 / rateHz_;
    // The supply puts V_T across wire + R0 (thesis 7.2: gain 4 on the DAQ output); the wire gets
    // its share of the divider (4.2). The drive reaches V_T through the rig's RC low-pass
    // (simulation.drive_tau_s, thesis 7.2): V_T moves exponentially towards the set-point, in
    // kDriveSteps linear pieces per sample, and each sample reads V_T at its own instant (as the
    // ADC does). drive_tau_s 0: a step at the sample, held over the interval.
    const double target_V = output_ * config_.analog.gain * config_.analog.fullScale_V;
    const double R0 = config_.conditioning.R0_ohm;
    const double Rw = truth_.R_ohm > 0 ? truth_.R_ohm : 20.0;
    const double tau = config_.simulation.driveTau_s;
    if (!(tau > 0)) {
        driveV_T_ = target_V;
        plant_->advance(dt, driveV_T_ * Rw / (Rw + R0));
    } else {
        constexpr int kDriveSteps = 5;
        const double h = dt / kDriveSteps, decay = std::exp(-h / tau);
        for (int i = 0; i < kDriveSteps; ++i) {
            const double Va = driveV_T_, Vb = target_V + (driveV_T_ - target_V) * decay;
            plant_->advance(h, Va * Rw / (Rw + R0), Vb * Rw / (Rw + R0));
            driveV_T_ = Vb;
        }
    }
    const double V_T = driveV_T_;
    truth_ = plant_->sample();
    // From the sample count, not by summing dt: no drift (0.019999999999999997) over hours.
    t_s_ = simStart_s_ + double(++streamSamples_) / rateHz_;
    const double Rnow = truth_.R_ohm;
    const double V_sma = V_T * Rnow / (Rnow + R0);
    const double laser =
        kLaserRestVoltage_V + truth_.delta_mm / config_.conditioning.laserGain_mm_per_V; // inverse of (4.1)
    // As many conversions per channel as the firmware makes at this rate (fw_oversample.h).
    const int n = config_.simulation.adcAveraging
                      ? smaAdcAverages(std::uint16_t(std::clamp<long>(std::lround(rateHz_), 1, 65535)))
                      : 1;
    RawSample s;
    s.seq = ++seq_;
    s.t_s = t_s_;
    s.counts[0] = channel(V_T, config_.conditioning.dividerVT, config_.simulation.noiseVT_V, n);
    s.counts[1] = channel(V_sma, config_.conditioning.dividerVsma, config_.simulation.noiseVsma_V, n);
    s.counts[2] = channel(laser, 1.0, config_.simulation.noiseLaser_V, n);
    s.adcAverages = n;
    s.outputFraction = output_;
    s.truth = {truth_.T, truth_.sigma, truth_.xi, truth_.xiS, truth_.R_ohm, truth_.delta_mm};
    return s;
}

void SimulatedDaq::acknowledge(std::uint64_t seq) {
    acked_ = std::max(acked_, seq);
    lastAck_s_ = hostTime_s();
    if (streaming_ && !config_.simulation.realTime && seq_ - acked_ < std::uint64_t(kLead)) produce(kBlock);
}

void SimulatedDaq::produce(int n) {
    if (n <= 0) return;
    auto block = std::make_shared<RawSampleBlock>();
    block->samples.reserve(std::size_t(n));
    for (int i = 0; i < n; ++i) block->samples.push_back(makeSample());
    block->link.frames = seq_;
    emit samplesReady(block);
}

void SimulatedDaq::onTick() {
    if (!streaming_) return;
    if (config_.simulation.realTime) {
        const double due = simStart_s_ + (hostTime_s() - wallStart_s_) * config_.simulation.speed;
        produce(int(std::min(5000.0, std::floor((due - t_s_) * rateHz_ + 1e-9))));
    } else if (hostTime_s() - lastAck_s_ > 0.02) {
        produce(kBlock); // nobody acknowledges: free-run slowly
    }
}

} // namespace sma::dev
