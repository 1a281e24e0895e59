#pragma once
// The smasense-cli subcommands. Each takes the arguments after its name and returns the
// process exit code (cli_output.h); usage errors throw UsageError.
#include <string>
#include <vector>

namespace sma::cli {

using Args = std::vector<std::string>;
int simulateCommand(const Args& args);
int paramsCommand(const Args& args);
int estimateCommand(const Args& args);
int calibrateCommand(const Args& args); // calibrate_command.cpp: the workflows of core/calibration
int calibrateNoiseCommand(const Args& args);   // calibrate_recordings.cpp: noise, q-sweep and heat,
int calibrateQSweepCommand(const Args& args);  // on one recording or a batch
int calibrateHeatCommand(const Args& args);
int calibrateControl(const Args& args);     // control_command.cpp: the controller's gains (issue 23)
int controlTargetsCommand(const Args& args); // control_command.cpp: the controller's figures
int calibrateAnnCommand(const Args& args); // calibrate_ann_command.cpp: the networks of thesis 6.3
int identifiabilityCommand(const Args& args); // identifiability_command.cpp: Cramér–Rao bounds
int bayesOracleCommand(const Args& args);     // bayes_oracle_command.cpp: exact Bayes estimate of one record
#ifdef SMA_HAVE_SESSION
int runCommand(const Args& args); // run_command.cpp: needs the devices (SMA_BUILD_GUI)
int evaluateCommand(const Args& args); // evaluate_command.cpp: the evaluation matrix (the simulated rig)
#endif

} // namespace sma::cli
