#pragma once
// The resistance noise a rig's signal chain puts on a wire: what `identifiability --chain rig` weighs
// each sample by, so the information limits of the rig-chain targets (issue 18) use the rig's own noise
// and its blind spots rather than a constant sd.
#include "devices/rig/rig_config.h"

namespace sma::dev {

// The sd (Ω) of the R the rig reports for a wire of resistance R_ohm (leads included) with V_wire
// volts across it: the divider (4.2) at V_T = V_wire (R + R0) / R, each reading's channel noise and
// quantisation, averaged as the firmware does at the rig's rate (smaAdcAverages; one conversion for a
// simulated rig with adc_averaging off), by SignalConditioner::resistanceVariance. NaN where the rig
// reports no R: too little current or too few counts (0 V), or an sd above maxRelativeSdR of R.
// Throws RigConfigError when the rig file gives no channel noise (a hardware rig must state
// conditioning.channel_noise_V for this).
double rigResistanceSd(const RigConfig& rig, double V_wire, double R_ohm);

} // namespace sma::dev
