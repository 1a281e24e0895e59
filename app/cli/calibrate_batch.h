#pragma once
// `smasense-cli calibrate <what>` over several recordings and folders (issue 24, item 4): the
// workflow runs on each recording alone, and the results are one table (--json one object with
// a row per recording, --out one CSV). A bad recording is reported by name and skipped; the
// rest is analysed (exit 1 afterwards). A batch writes no parameter set.
#include <functional>
#include <string>
#include <vector>

#include "json/json_value.h"

namespace sma::cli {

class ArgParser;

// One recording's result: the object the workflow's --json prints (a "warnings" array, when
// it has one, is reported per recording). Throws on a bad recording (std::exception, skipped) or
// a bad option (UsageError, which ends the batch).
using CalibrateOne = std::function<json::Value(const std::string& file)>;

// tableKeys: the result's top-level keys the text table shows (CSV and JSON hold them all).
int calibrateBatch(const std::string& cmd, const ArgParser& ap, const std::vector<std::string>& ins,
                   const std::vector<std::string>& tableKeys, const CalibrateOne& one);

// Whether ins make a batch: more than one value, or a folder.
bool isBatch(const std::vector<std::string>& ins);

} // namespace sma::cli
