#pragma once
// Shared helpers of the CLI subcommands: exit codes, number formatting, common options.
#include <string>

#include "json/json_value.h"
#include "model/sma_model.h"

namespace sma::cli {

// Exit codes: 0 success, 1 input error (bad file/data, names file and line), 2 usage error,
// 3 runtime failure (device fault, filter diverged when that is fatal).
enum ExitCode { kOk = 0, kInputError = 1, kUsageError = 2, kRuntimeError = 3 };

std::string fixed(double v, int decimals);
// A number with `decimals` digits (or "-" when not finite) right-aligned in `width` columns, so a
// table lines up under its header whatever the magnitudes.
std::string cell(double v, int decimals, int width);
void printJson(const json::Value& v);  // one compact JSON object on stdout, newline-terminated

class ArgParser;
// The --system option (spring|beam); UsageError "<command>: --system: ..." for anything else.
SystemKind systemOption(const ArgParser& ap, const std::string& command);

} // namespace sma::cli
