// smasense-cli params show|check|list
#include <iostream>

#include "cli/arg_parser.h"
#include "cli/cli_output.h"
#include "cli/commands.h"
#include "model/material_params.h"
#include "model/phase_diagram.h"

namespace sma::cli {

namespace {
int show(const Args& args) {
    ArgParser ap("smasense-cli params show",
                 "Prints a parameter set as the JSON the tools read. Start from a builtin and edit a copy:\n"
                 "  smasense-cli params show thesis-table-3.1 > my-wire.json");
    ap.positional("name", "builtin name or JSON file");
    if (!ap.parse(args)) return kOk;
    try {
        MaterialParams p = loadParams(ap.positionalValue(0));
        std::cout << json::dump(p.toJson(), 2) << "\n";
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kInputError;
    }
    return kOk;
}

int check(const Args& args) {
    ArgParser ap("smasense-cli params check",
                 "Validates a parameter set and names every bad field; exit 0 if valid, 1 if not.");
    ap.positional("file", "JSON file (or builtin name)");
    ap.flag("json", "print the result as JSON: {\"valid\": bool, \"errors\": [...]}");
    if (!ap.parse(args)) return kOk;
    const std::string spec = ap.positionalValue(0);
    std::vector<std::string> errors;
    MaterialParams p;
    try {
        p = loadParams(spec);
        errors = p.validate();
    } catch (const std::exception& e) {
        // Parse errors (file:line:col) and field errors (one per line) from the reader.
        std::string msg = e.what();
        size_t start = 0;
        while (start < msg.size()) {
            size_t nl = msg.find('\n', start);
            std::string line = msg.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
            if (!line.empty() && line.back() != ':') errors.push_back(line.find_first_not_of(' ') == std::string::npos
                                                                            ? line
                                                                            : line.substr(line.find_first_not_of(' ')));
            if (nl == std::string::npos) break;
            start = nl + 1;
        }
        if (errors.empty()) errors.push_back(msg);
    }
    if (ap.isSet("json")) {
        json::Value j;
        j.set("file", spec);
        j.set("valid", errors.empty());
        json::Array arr;
        for (const auto& e : errors) arr.emplace_back(e);
        j.set("errors", arr);
        printJson(j);
    } else if (errors.empty()) {
        PhaseDiagram d(p.material);
        std::cout << spec << ": valid parameter set '" << p.name << "'\n";
        std::cout << "  zones: " << (d.overlapsAtZeroStress() ? "overlap at zero stress" : "separated at zero stress");
        if (auto r = d.overlapStressRange(1000.0))
            std::cout << "; strips intersect for sigma in [" << fixed(r->first, 1) << ", " << fixed(r->second, 1)
                      << "] MPa";
        std::cout << "\n  zone algorithm: "
                  << (d.algorithm() == ZoneAlgorithm::Overlapped ? "overlapped (6.2.1)" : "separated (2.7)") << "\n";
    } else {
        std::cerr << spec << ": " << errors.size() << " problem" << (errors.size() > 1 ? "s" : "") << "\n";
        for (const auto& e : errors) std::cerr << "  " << e << "\n";
    }
    return errors.empty() ? kOk : kInputError;
}

int list(const Args& args) {
    ArgParser ap("smasense-cli params list", "Lists the builtin parameter sets.");
    ap.flag("json", "print the list as JSON: {\"params\": [{\"name\": ..., \"description\": ...}, ...]}");
    if (!ap.parse(args)) return kOk;
    json::Array sets;
    for (const auto& n : builtinParamNames()) {
        MaterialParams p = loadParams(n);
        if (!ap.isSet("json")) {
            std::cout << n << "\n    " << p.description << "\n";
            continue;
        }
        json::Value o;
        o.set("name", n);
        o.set("description", p.description);
        sets.push_back(o);
    }
    if (ap.isSet("json")) {
        json::Value j;
        j.set("params", sets);
        printJson(j);
    }
    return kOk;
}
} // namespace

int paramsCommand(const Args& args) {
    const std::string usage =
        "usage: smasense-cli params show <builtin|file> | check <file> [--json] | list [--json]\n"
        "  show   print a parameter set as JSON (start from a builtin and edit a copy)\n"
        "  check  validate a parameter file and name every bad field\n"
        "  list   list the builtin sets\n";
    if (args.empty()) throw UsageError("smasense-cli params: missing subcommand\n" + usage);
    const std::string sub = args[0];
    Args rest(args.begin() + 1, args.end());
    if (sub == "show") return show(rest);
    if (sub == "check") return check(rest);
    if (sub == "list") return list(rest);
    if (sub == "--help" || sub == "-h") {
        std::cout << usage;
        return kOk;
    }
    throw UsageError("smasense-cli params: unknown subcommand '" + sub + "'\n" + usage);
}

} // namespace sma::cli
