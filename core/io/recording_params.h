#pragma once
// What a recording says about how it should be re-analysed, read from its metadata
// (docs/recording-format.md): the parameter set it names and the measurement noise it was made
// with. One rule for every reader (smasense-cli estimate / calibrate, offline analysis, the
// calibration panels), so they all re-run a recording the same way.
#include <string>

#include "io/recording_data.h"
#include "model/material_params.h"
#include "model/sma_model.h"

namespace sma {

// The set a recording names: its "params" metadata (a builtin or a file) when that loads, else
// the full set it embeds ("params_json": simulations and GUI sessions, including edited sets),
// else thesis-table-3.1. label says which. Not validated: callers decide what an invalid set means.
MaterialParams paramsOfRecording(const Recording& rec, std::string* label = nullptr);

// The bias system it was recorded with ("system" metadata), else spring. Throws
// std::invalid_argument naming the file for an unknown system.
SystemKind systemOfRecording(const Recording& rec);

// A numeric metadata value, parsed strictly (the whole value, '.' decimal, finite, in [lo, hi]);
// NaN when the key is absent. Throws std::invalid_argument naming the file and the key.
double metadataNumber(const Recording& rec, const std::string& key, double lo, double hi);

// The measurement variance the recording was made with, ohm^2: its "noise_R_ohm" squared (an sd
// in [1e-9, 100] ohm, metadataNumber), else fallback when the key is absent.
double measurementVarianceOfRecording(const Recording& rec, double fallback);

} // namespace sma
