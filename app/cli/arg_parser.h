#pragma once
// The options of one CLI subcommand, parsed by CLI11 (Debian's libcli11-dev): --name value,
// --name=value, flags, positional arguments. Values are read locale-independently; wrong usage
// throws UsageError naming the option (the CLI exits 2 on it); --help prints help().
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sma::cli {

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class ArgParser {
public:
    ArgParser(std::string command, std::string synopsis) : command_(std::move(command)), synopsis_(std::move(synopsis)) {}

    void option(const std::string& name, const std::string& valueName, const std::string& help,
                std::optional<std::string> def = std::nullopt);
    // An option without which the command cannot run: "(required)" in help(), and parse() throws
    // UsageError "<command>: --name is required (see <command> --help)" when it is missing.
    void required(const std::string& name, const std::string& valueName, const std::string& help);
    // An option that may be given several times: every value is kept, in order (all()); get()
    // of one given more than once is a UsageError, never the last one silently.
    void repeatable(const std::string& name, const std::string& valueName, const std::string& help,
                    bool isRequired = false);
    void flag(const std::string& name, const std::string& help);
    void positional(const std::string& name, const std::string& help, bool required = true);

    // Returns false when --help was given (the help text was printed).
    bool parse(const std::vector<std::string>& args);

    bool has(const std::string& name) const;
    std::string get(const std::string& name) const;  // value or default; throws UsageError if absent
    std::optional<std::string> maybe(const std::string& name) const;
    std::vector<std::string> all(const std::string& name) const;  // every value of a repeatable option
    double number(const std::string& name) const;    // parsed locale-independently; UsageError if bad
    long long integer(const std::string& name) const;
    bool isSet(const std::string& flag) const { return flags_.count(flag) > 0; }
    const std::string& positionalValue(size_t i) const { return positionals_.at(i); }
    size_t positionalCount() const { return positionals_.size(); }

    std::string help() const;

private:
    struct Opt {
        std::string name, valueName, help;
        std::optional<std::string> def;
        bool isFlag = false;
        bool isRequired = false;
        bool repeats = false;
    };
    struct Pos {
        std::string name, help;
        bool required;
    };
    std::string command_, synopsis_;
    std::vector<Opt> opts_;
    std::vector<Pos> pos_;
    std::map<std::string, std::string> values_;
    std::map<std::string, std::vector<std::string>> lists_;  // repeatable options' values
    std::map<std::string, bool> flags_;
    std::vector<std::string> positionals_;
    const Opt* find(const std::string& name) const;
    void checkRequired() const;
};

} // namespace sma::cli
