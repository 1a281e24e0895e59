#pragma once
// The standalone mode (thesis Fig. 7.7): with pin 7 tied to GND at reset the board needs no host.
// It plays the waveform stored in its flash (SMA_FIRMWARE_STANDALONE_WAVEFORM, generated into
// fw_standalone_wave.h at build time), runs the on-board 2-state EKF on its own samples and streams
// the same P and E frames a host would get, framed by M frames (PROTOCOL.md, "Standalone mode").
// Its safety needs no host: the hard maximum duty (SMA_HARD_MAX_DUTY) and the rig's
// limits.max_voltage_V bound every set-point; the run ends with the output at 0 V at the end of
// the waveform or at SMA_STANDALONE_MAX_RUN_MS, whichever is first, when the EKF's temperature
// reaches limits.max_wire_temperature_C, when the estimate diverges, or on the first host frame.
// The AVR watchdog still resets a hung loop with the output off.
#include <stdint.h>

#include "fw_sampler.h"

// Pin 7 (PD7) is read once, with its pull-up, at reset: low = standalone.
bool standaloneStrapped();
// Starts the program: 100 Hz averaged sampling, the on-board ekf-explicit, the M,RUN frame.
void standaloneBegin();
bool standaloneRunning();
// After each sample's P and E frames: the limits, then the set-point of the program at the
// sample's time.
void standaloneSample(const SampleSet& s);
// Ends a running program (reason: the M,END frame's field), output 0 V first.
void standaloneEnd(const char* reason);
