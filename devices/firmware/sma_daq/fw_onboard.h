#pragma once
// The on-board estimator (PROTOCOL.md, "On-board estimate"): turns each sample's own ADC
// readings into V_SMA and R (4.2, 7.4: the rig's conditioning, generated into fw_params.h),
// steps the chosen EKF (fw_ekf.h) and reports the estimate in an E frame after the sample's
// P/S frame. Pin 13 (PB5) is high while a step runs, so a scope on a board, or simavr's cycle
// counter (tools/simavr_host --step-pin), times it.
#include <stdint.h>

#include "fw_sampler.h"

// form: FW_EKF_EXPLICIT or FW_EKF_AUG; starts at the parameter set's rest state.
void onboardBegin(uint8_t form);
// A new run (G): the estimate restarts at the rest state, like the host's filter.
void onboardRestart();
void onboardEnd();
bool onboardActive();
// One sample: counts are the means (tenths of a count when averaged, raw counts otherwise) as
// the sample frame reports them, so the host's filter of the same form sees the same numbers.
void onboardSample(uint32_t t_ms, const uint16_t counts[3], bool tenths);
// The estimate's temperature (C), whether it diverged, and the last measured R (NaN: none), for
// the standalone mode's limits (fw_standalone.h).
float onboardTemperature();
bool onboardDiverged();
float onboardLastR();
