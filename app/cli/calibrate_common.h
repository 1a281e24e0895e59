#pragma once
// What the `smasense-cli calibrate` workflows share (calibrate_command.cpp, calibrate_recordings.cpp):
// number formatting, the parameter set and system options, and the --out / --force rule.
#include <string>

#include "io/recording_data.h"
#include "model/material_params.h"
#include "model/sma_model.h"

namespace sma::cli {

class ArgParser;

std::string num(double v, int decimals);  // fixed decimals, "-" when not finite
std::string sci(double v);                // "%.4g", "-" when not finite
std::string pad(std::string s, std::size_t n);  // right-aligned in n columns

MaterialParams validated(MaterialParams p);
MaterialParams loadSet(const std::string& spec);  // a parameter set named on the command line; validated

// --system, else the recording's (a bad recorded value names the file), else spring.
SystemKind systemOf(const ArgParser& ap, const Recording* rec, const std::string& cmd);

// --out, --name and --force of the workflows that write a NEW parameter set.
void addOutOptions(ArgParser& ap, bool outRequired = false);
// Refuses an --out that is the input set, or that exists without --force (the message names it).
void checkOut(const std::string& out, const std::string& inputSpec, bool force);
// Writes the calibrated set to --out (named after the file unless --name), never over the input.
void writeOut(const ArgParser& ap, MaterialParams p, const std::string& inputSpec);

} // namespace sma::cli
