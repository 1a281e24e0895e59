#include "onboard_run.h"

#include <QTemporaryDir>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include "devices/daq/serial_daq.h"
#include "devices/rig/rig_config.h"
#include "devices/rig/signal_conditioner.h"
#include "estimators/estimator.h"
#include "model/material_params.h"
#include "model/sma_model.h"
#include "qt_wait.h"
#include "sim/gaussian_noise.h"
#include "sim/simulated_experiment.h"
#include "simavr_board.h"
#include "waveform/waveform_loader.h"

namespace sma::dev::test {
namespace {

constexpr const char* kParams = "thesis-table-3.1"; // the set the firmware is generated from (CMake default)
// sd of the analog inputs, mV at the ADC pin: simavr's ADC is noiseless, and without about a
// count of noise the 16 averaged conversions would all give the same code (PROTOCOL.md).
constexpr double kInputNoise_mV = 4.0;

// The plant at 1 kHz as "t_ms mV0 mV1 mV2" (A0 = V_T/2, A1 = V_SMA/2, A2 = laser 2.5 V).
double writePlantTable(const std::string& path, const std::string& waveform, std::uint64_t seed) {
    const MaterialParams p = loadParams(kParams);
    const SmaModel model(p, SystemKind::Spring);
    const Waveform wave = loadWaveform(waveform);
    SimulatedExperimentOptions opt;
    opt.dt_s = 1e-3;
    opt.noiseR_ohm = opt.noiseLaser_mm = opt.noiseV_V = 0.0;
    GaussianNoise noise(seed);
    std::ofstream out(path);
    long k = 0;
    const SimulationSummary s = runSimulatedExperiment(model, wave, opt, [&](const ExperimentRow& r) {
        const auto mv = [&](double v) { return long(std::lround(v / 2.0 * 1000.0 + noise(kInputNoise_mV))); };
        out << k++ << ' ' << mv(r.V_T_V) << ' ' << mv(r.V_sma_V) << " 2500\n";
    });
    return s.duration_s;
}

struct Board {
    SerialDaqConfig::Onboard form;
    std::unique_ptr<SimavrBoard> sim;
    std::unique_ptr<SerialDaq> daq;
    QObject context;
    std::vector<RawSample> samples;
    int wdt = 0, faults = 0;
    bool opened = false, streaming = false;
    proto::LinkStats link;
};

void connectBoard(Board& b) {
    QObject::connect(b.daq.get(), &DaqDevice::opened, &b.context, [&b](const DaqInfo&) { b.opened = true; });
    QObject::connect(b.daq.get(), &DaqDevice::streamingStarted, &b.context, [&b](double) { b.streaming = true; });
    QObject::connect(b.daq.get(), &DaqDevice::fault, &b.context, [&b](const DeviceFault& f) {
        if (f.kind == FaultKind::DeviceWatchdog) ++b.wdt;
        else ++b.faults;
    });
    QObject::connect(b.daq.get(), &DaqDevice::samplesReady, &b.context, [&b](const RawBlockPtr& blk) {
        b.samples.insert(b.samples.end(), blk->samples.begin(), blk->samples.end());
        b.link = blk->link;
    });
}

// The host's filter of the same form on the board's samples, conditioned as the app does.
void compare(const Board& b, OnboardRunResult& r) {
    const MaterialParams p = loadParams(kParams);
    auto host = est::makeOnboardFormEstimator(b.form == SerialDaqConfig::Onboard::EkfAug ? "ekf-aug" : "ekf-explicit",
                                              p, SystemKind::Spring);
    SignalConditioner cond(loadRigConfig(SMA_RIG_DIR "/thesis-arduino.json").conditioning);
    double sum2 = 0, sumT2 = 0, sumS2 = 0;
    std::uint64_t lastSeq = 0;
    for (const RawSample& raw : b.samples) {
        if (r.samples > 0 && raw.seq > lastSeq + 1) r.samplesLost += raw.seq - lastSeq - 1;
        lastSeq = raw.seq;
        ++r.samples;
        const RigSample s = cond.condition(raw);
        const est::Estimate& e = host->step(est::Sample{s.t_s, s.V_sma_V, s.R_meas_ohm, s.R_var_ohm2});
        if (!raw.onboard.known()) continue;
        ++r.withEstimate;
        const double d = raw.onboard.delta_mm - e.delta_mm;
        sum2 += d * d;
        if (std::abs(d) > r.deltaMax_mm) r.deltaMaxAt_s = s.t_s - b.samples.front().t_s;
        r.deltaMax_mm = std::max(r.deltaMax_mm, std::abs(d));
        sumT2 += std::pow(raw.onboard.T_C - e.T_C, 2);
        sumS2 += std::pow(raw.onboard.sigma_MPa - e.sigma_MPa, 2);
        r.boardStepUsMax = std::max(r.boardStepUsMax, raw.onboard.step_us);
        // t, the board's step, zone, T, sigma, then the host's zone, T, sigma and the delta difference
        if (std::getenv("SMA_DUMP_STEPS"))
            std::fprintf(stderr, "STEP %d %.3f %.1f %d %.4f %.4f %d %.4f %.4f %.5f\n", int(b.form), s.t_s,
                         raw.onboard.step_us, raw.onboard.zone, raw.onboard.T_C, raw.onboard.sigma_MPa, int(e.zone),
                         e.T_C, e.sigma_MPa, d);
    }
    const double n = double(std::max<std::size_t>(1, r.withEstimate));
    r.deltaRmse_mm = std::sqrt(sum2 / n);
    r.Trmse_C = std::sqrt(sumT2 / n);
    r.sigmaRmse_MPa = std::sqrt(sumS2 / n);
}

void readFigures(Board& b, OnboardRunResult& r) {
    unsigned long long first = 0, last = 0;
    if (auto s = b.sim->ask("steps?", "steps ", 3000))
        std::sscanf(s->c_str(), "%llu %lf %llu %*u %llu %llu %llu", &r.steps, &r.stepCyclesMean, &r.stepCyclesMax,
                    &r.stepGapCyclesMax, &first, &last);
    constexpr double kCyclesPerSample = 16e6 / 100.0;  // 100 Hz at 16 MHz
    if (r.steps > 0 && last >= first)
        r.boardSkipped = std::llround(double(last - first) / kCyclesPerSample) + 1 - (long long)r.steps;
    if (auto s = b.sim->ask("ram?", "ram ", 3000)) std::sscanf(s->c_str(), "%u %u", &r.staticRam, &r.stackPeak);
}

} // namespace

std::vector<OnboardRunResult> runOnboard(const std::string& waveform, const std::vector<SerialDaqConfig::Onboard>& forms,
                                         std::uint64_t seed) {
    std::vector<OnboardRunResult> results(forms.size());
    QString why;
    if (!SimavrBoard::available(&why)) {
        for (auto& r : results) r.error = why.toStdString();
        return results;
    }
    QTemporaryDir dir;
    const std::string table = dir.filePath(QStringLiteral("plant.txt")).toStdString();
    const double duration_s = writePlantTable(table, waveform, seed);
    std::vector<std::unique_ptr<Board>> boards;
    for (auto form : forms) {
        auto b = std::make_unique<Board>();
        b->form = form;
        b->sim = std::make_unique<SimavrBoard>(QStringList{QStringLiteral("--plant"), QString::fromStdString(table)});
        SerialDaqConfig cfg;
        cfg.port = b->sim->pty();
        cfg.onboard = form;
        b->daq = std::make_unique<SerialDaq>(cfg);
        connectBoard(*b);
        b->daq->open();
        boards.push_back(std::move(b));
    }
    const auto all = [&](auto pred) {
        return std::all_of(boards.begin(), boards.end(), [&](const auto& b) { return pred(*b); });
    };
    if (!waitUntil([&] { return all([](const Board& b) { return b.opened; }); }, 8000)) {
        for (auto& r : results) r.error = "the emulated boards did not handshake";
        return results;
    }
    for (auto& b : boards) b->daq->startStreaming(100);
    waitUntil([&] { return all([](const Board& b) { return b.streaming; }); }, 3000);
    for (auto& b : boards) b->sim->ask("play");
    const std::size_t want = std::size_t(duration_s * 100.0);
    waitUntil([&] { return all([&](const Board& b) { return b.samples.size() >= want; }); },
              int(duration_s * 4000.0) + 30000);
    for (std::size_t i = 0; i < boards.size(); ++i) {
        Board& b = *boards[i];
        OnboardRunResult& r = results[i];
        readFigures(b, r);
        b.daq->stopStreaming();
        spin(100);
        r.framesMissed = b.link.framesMissed;
        r.rejected = b.link.rejected();
        r.watchdogFaults = b.wdt;
        r.otherFaults = b.faults;
        compare(b, r);
        r.ran = r.samples >= want;
        if (!r.ran) r.error = "only " + std::to_string(r.samples) + " of " + std::to_string(want) + " samples arrived";
    }
    return results;
}

} // namespace sma::dev::test
