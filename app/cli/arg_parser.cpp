#include "cli/arg_parser.h"

#include <charconv>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

namespace sma::cli {

void ArgParser::option(const std::string& name, const std::string& valueName, const std::string& help,
                       std::optional<std::string> def) {
    opts_.push_back({name, valueName, help, std::move(def), false, false, false});
}

void ArgParser::required(const std::string& name, const std::string& valueName, const std::string& help) {
    opts_.push_back({name, valueName, help, {}, false, true, false});
}

void ArgParser::repeatable(const std::string& name, const std::string& valueName, const std::string& help,
                           bool isRequired) {
    opts_.push_back({name, valueName, help, {}, false, isRequired, true});
}

void ArgParser::flag(const std::string& name, const std::string& help) {
    opts_.push_back({name, "", help, {}, true, false, false});
}

void ArgParser::positional(const std::string& name, const std::string& help, bool required) {
    pos_.push_back({name, help, required});
}

const ArgParser::Opt* ArgParser::find(const std::string& name) const {
    for (const auto& o : opts_)
        if (o.name == name) return &o;
    return nullptr;
}

bool ArgParser::parse(const std::vector<std::string>& args) {
    for (const std::string& a : args)
        if (a == "--help" || a == "-h") {
            std::cout << help();
            return false;
        }
    // CLI11 matches the tokens (--name value, --name=value, flags, positionals); the values stay
    // text, read by number() and integer() with from_chars, which no locale can change.
    CLI::App app(synopsis_, command_);
    app.set_help_flag();  // ours above: the help text is help()'s
    app.allow_extras();   // unknown options and surplus arguments are reported below, in our words
    std::map<std::string, CLI::Option*> given;
    std::map<std::string, bool> flagValues;
    for (const Opt& o : opts_) {
        if (o.isFlag)
            given[o.name] = app.add_flag("--" + o.name, flagValues[o.name]);
        else if (o.repeats)
            given[o.name] = app.add_option("--" + o.name, lists_[o.name])->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
        else
            given[o.name] = app.add_option("--" + o.name, values_[o.name])
                                ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // the last one counts
    }
    std::vector<std::string> posValues(pos_.size());
    for (std::size_t i = 0; i < pos_.size(); ++i) app.add_option("positional" + std::to_string(i), posValues[i]);

    for (const std::string& a : args)
        if (a.rfind("--", 0) == 0 && a.find('=') != std::string::npos) {
            const std::string name = a.substr(2, a.find('=') - 2);
            if (const Opt* o = find(name); o && o->isFlag) throw UsageError(command_ + ": --" + name + " takes no value");
        }
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    try {
        app.parse(reversed);
    } catch (const CLI::ArgumentMismatch& e) {
        for (const Opt& o : opts_)
            if (std::string(e.what()).rfind("--" + o.name + ":", 0) == 0)
                throw UsageError(command_ + ": --" + o.name + " needs a value <" + o.valueName + ">");
        throw UsageError(command_ + ": " + e.what() + " (see " + command_ + " --help)");
    } catch (const CLI::ParseError& e) {
        throw UsageError(command_ + ": " + e.what() + " (see " + command_ + " --help)");
    }
    for (const std::string& extra : app.remaining()) {
        if (extra.size() > 1 && extra[0] == '-' && extra != "--")
            throw UsageError(command_ + ": unknown option " + extra.substr(0, extra.find('=')) + " (see " + command_ +
                             " --help)");
        throw UsageError(command_ + ": unexpected argument '" + extra + "'");
    }
    for (const Opt& o : opts_) {
        if (given[o.name]->count() == 0) {
            values_.erase(o.name);
            lists_.erase(o.name);
        } else if (o.isFlag) {
            flags_[o.name] = true;
        } else if (o.repeats && lists_[o.name].size() == 1) {
            values_[o.name] = lists_[o.name].front();
        }
    }
    for (std::size_t i = 0; i < pos_.size(); ++i) {
        if (app.get_option("positional" + std::to_string(i))->count() == 0) break;
        positionals_.push_back(posValues[i]);
    }
    std::size_t required = 0;
    for (const auto& p : pos_) required += p.required ? 1 : 0;
    if (positionals_.size() < required)
        throw UsageError(command_ + ": missing argument <" + pos_[positionals_.size()].name + "> (see " + command_ + " --help)");
    checkRequired();
    return true;
}

void ArgParser::checkRequired() const {
    for (const Opt& o : opts_)
        if (o.isRequired && !values_.count(o.name) && !lists_.count(o.name))
            throw UsageError(command_ + ": --" + o.name + " is required (see " + command_ + " --help)");
}

std::vector<std::string> ArgParser::all(const std::string& name) const {
    if (auto it = lists_.find(name); it != lists_.end()) return it->second;
    if (auto v = maybe(name)) return {*v};
    return {};
}

bool ArgParser::has(const std::string& name) const {
    if (values_.count(name) || lists_.count(name)) return true;
    const Opt* o = find(name);
    return o && o->def.has_value();
}

std::optional<std::string> ArgParser::maybe(const std::string& name) const {
    if (auto it = lists_.find(name); it != lists_.end() && it->second.size() > 1)
        throw UsageError(command_ + ": --" + name + " is given " + std::to_string(it->second.size()) +
                         " times; this takes one");
    if (auto it = values_.find(name); it != values_.end()) return it->second;
    const Opt* o = find(name);
    if (o && o->def) return o->def;
    return std::nullopt;
}

std::string ArgParser::get(const std::string& name) const {
    auto v = maybe(name);
    if (!v) throw UsageError(command_ + ": --" + name + " is required (see " + command_ + " --help)");
    return *v;
}

double ArgParser::number(const std::string& name) const {
    const std::string s = get(name);
    double v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size())
        throw UsageError(command_ + ": --" + name + " expects a number, got '" + s + "'");
    return v;
}

long long ArgParser::integer(const std::string& name) const {
    const std::string s = get(name);
    long long v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size())
        throw UsageError(command_ + ": --" + name + " expects an integer, got '" + s + "'");
    return v;
}

std::string ArgParser::help() const {
    std::ostringstream os;
    os << "usage: " << command_;
    for (const auto& p : pos_) os << (p.required ? " <" : " [<") << p.name << (p.required ? ">" : ">]");
    os << " [options]\n\n" << synopsis_ << "\n";
    if (!pos_.empty()) {
        os << "\narguments:\n";
        for (const auto& p : pos_) os << "  " << p.name << "\n      " << p.help << "\n";
    }
    os << "\noptions:\n";
    for (const auto& o : opts_) {
        os << "  --" << o.name;
        if (!o.isFlag) os << " <" << o.valueName << ">";
        if (o.isRequired) os << "  (required)";
        if (o.repeats) os << "  (repeatable)";
        os << "\n      " << o.help;
        if (o.def) os << " (default: " << *o.def << ")";
        os << "\n";
    }
    os << "  --help\n      show this help\n";
    return os.str();
}

} // namespace sma::cli
