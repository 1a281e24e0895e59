#pragma once
// Firmware-in-the-loop runs of the on-board EKF (issue 22): the plant simulator (core/sim) drives
// a waveform open loop, its V_T/2 and V_SMA/2 at 1 kHz become simavr's A0/A1 inputs
// (sma_simavr_host --plant), the real firmware samples them at 100 Hz and runs its EKF, the real
// driver (SerialDaq) collects samples and E frames, and the host's double-precision filter of the
// same form runs on the very samples the board reported. Used by simavr_onboard_test.cpp and the
// smaonboard-bench figures.
#include <QString>

#include <cstdint>
#include <string>
#include <vector>

#include "devices/daq/serial_daq_config.h"

namespace sma::dev::test {

struct OnboardRunResult {
    bool ran = false;
    std::string error;           // why it did not run (empty when ran)
    std::size_t samples = 0;     // samples received
    std::size_t withEstimate = 0; // of them with the board's E frame
    std::uint64_t samplesLost = 0; // gaps in the sample numbers
    std::uint64_t framesMissed = 0, rejected = 0;
    int watchdogFaults = 0;      // F,WDT: the heartbeat was not served in time
    int otherFaults = 0;
    double deltaRmse_mm = 0, deltaMax_mm = 0;  // on-board vs host filter of the same form
    double deltaMaxAt_s = 0;     // device time of the largest difference (from the first sample)
    double Trmse_C = 0, sigmaRmse_MPa = 0;
    double boardStepUsMax = 0;   // the board's own micros() figure, from the E frames
    // simavr's cycle counter on pin 13 (steps?): n, mean, max, the longest start-to-start gap.
    unsigned long long steps = 0;
    double stepCyclesMean = 0;
    unsigned long long stepCyclesMax = 0, stepGapCyclesMax = 0;
    // Samples the board itself skipped: the 100 Hz ticks from its first step to its latest, less
    // the steps (simulated time: immune to a starved host or pty, which lose frames instead).
    long long boardSkipped = 0;
    unsigned staticRam = 0, stackPeak = 0;  // ram?
};

// waveform: a builtin name ("thesis-full"); one emulated board per form (EkfExplicit, EkfAug),
// all running at once on the same plant table. Real time: a 30 s waveform takes about 35 s.
std::vector<OnboardRunResult> runOnboard(const std::string& waveform, const std::vector<SerialDaqConfig::Onboard>& forms,
                                         std::uint64_t seed = 1);

} // namespace sma::dev::test
