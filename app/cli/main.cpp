// smasense-cli: the headless tool. Subcommands live in one file each (commands.h).
#include <iostream>
#include <string>

#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "app_version.h"

namespace {
const char* kUsage =
    "usage: smasense-cli <command> [options]\n"
    "\n"
    "SMA SelfSense: self-sensing of shape memory alloy wire actuators from their resistance.\n"
    "\n"
    "commands:\n"
    "  simulate   run the plant model for a waveform and write a recording\n"
    "  params     show, check or list parameter sets\n"
    "  estimate   run state estimators over a recording and score them\n"
    "  calibrate  calibration workflows: stiffness, beam-modulus, noise, q-sweep, heat, temperatures\n"
    "  identifiability  Fisher information and Cramer-Rao bounds of the selfsense parameters\n"
    "  bayes-oracle     the exact Bayes displacement estimate of one simulated recording\n"
    "  control-targets  the displacement controller's figures on the simulated plant\n"
#ifdef SMA_HAVE_SESSION
    "  run        run a live experiment on a rig (simulated, Arduino, replay) and record it\n"
    "  evaluate   score the estimators on a matrix of simulated wires, waveforms and seeds\n"
#endif
    "\n"
    "Run 'smasense-cli <command> --help' for the options of a command.\n";
}

int main(int argc, char** argv) {
    using namespace sma::cli;
    std::ios::sync_with_stdio(false);
    if (argc < 2) {
        std::cerr << kUsage;
        return kUsageError;
    }
    const std::string cmd = argv[1];
    Args args(argv + 2, argv + argc);
    try {
        if (cmd == "simulate") return simulateCommand(args);
        if (cmd == "params") return paramsCommand(args);
        if (cmd == "estimate") return estimateCommand(args);
        if (cmd == "calibrate") return calibrateCommand(args);
        if (cmd == "identifiability") return identifiabilityCommand(args);
        if (cmd == "bayes-oracle") return bayesOracleCommand(args);
        if (cmd == "control-targets") return controlTargetsCommand(args);
#ifdef SMA_HAVE_SESSION
        if (cmd == "run") return runCommand(args);
        if (cmd == "evaluate") return evaluateCommand(args);
#endif
        if (cmd == "--help" || cmd == "-h" || cmd == "help") {
            std::cout << kUsage;
            return kOk;
        }
        if (cmd == "--version") {
            std::cout << "smasense-cli " << SMA_APP_VERSION << "\n";
            return kOk;
        }
        std::cerr << "smasense-cli: unknown command '" << cmd << "'\n" << kUsage;
        return kUsageError;
    } catch (const UsageError& e) {
        std::cerr << e.what() << "\n";
        return kUsageError;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }
}
