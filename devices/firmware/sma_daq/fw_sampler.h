#pragma once
// Timer-paced sampling of A0, A1, A2. Timer2 ticks at 1 kHz; every period the
// tick ISR starts an interrupt-driven conversion chain, so sampling never
// blocks the UART and its timing does not depend on the main loop. Averaging
// on (the host asked for it in the handshake): the chain converts A0, A1, A2
// round-robin n = smaAdcAverages(rate) times (fw_oversample.h) and sums per
// channel; interleaved, the three means stay as simultaneous as single
// conversions are (one conversion apart), which the ratio (4.2) needs.
#include <stdint.h>

struct SampleSet {
    uint16_t index; // counts every due sampling tick, taken or missed, so the link can number losses
    uint32_t t_ms;
    uint16_t adc[3]; // sum of n conversions per channel (n = 1: the raw count)
    uint16_t duty;
    uint8_t n;       // conversions per channel in this sample
};

void samplerBegin();
// rateHz must divide 1000 and lie in [SMA_MIN_RATE_HZ, SMA_MAX_RATE_HZ]; false otherwise.
bool samplerSetRate(uint16_t rateHz);
uint16_t samplerRate();
// Averaging on: n = smaAdcAverages(rate) conversions per channel; off: one (firmware 1.0).
void samplerSetAveraging(bool on);
void samplerStart(); // the first sample then has index 1
void samplerStop();
// Copies the latest complete sample and returns true once per sample.
bool samplerTake(SampleSet* out);
// Ticks whose sample was skipped because the previous one was not collected yet.
uint16_t samplerOverruns();
uint32_t samplerMillis(); // the 1 kHz tick counter (the firmware's clock: the Arduino core's Timer0 is not run)
// Microseconds on the same clock, 4 us resolution (Timer2's count within the tick), for the E frame's step time.
uint32_t samplerMicros();
