#include "cli/arg_parser.h"

#include <charconv>
#include <iostream>
#include <sstream>

namespace sma::cli {

void ArgParser::option(const std::string& name, const std::string& valueName, const std::string& help,
                       std::optional<std::string> def) {
    opts_.push_back({name, valueName, help, std::move(def), false});
}

void ArgParser::flag(const std::string& name, const std::string& help) { opts_.push_back({name, "", help, {}, true}); }

void ArgParser::positional(const std::string& name, const std::string& help, bool required) {
    pos_.push_back({name, help, required});
}

const ArgParser::Opt* ArgParser::find(const std::string& name) const {
    for (const auto& o : opts_)
        if (o.name == name) return &o;
    return nullptr;
}

bool ArgParser::parse(const std::vector<std::string>& args) {
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--help" || a == "-h") {
            std::cout << help();
            return false;
        }
        if (a.rfind("--", 0) == 0 && a.size() > 2) {
            std::string name = a.substr(2), value;
            bool inlineValue = false;
            if (auto eq = name.find('='); eq != std::string::npos) {
                value = name.substr(eq + 1);
                name = name.substr(0, eq);
                inlineValue = true;
            }
            const Opt* o = find(name);
            if (!o) throw UsageError(command_ + ": unknown option --" + name + " (see " + command_ + " --help)");
            if (o->isFlag) {
                if (inlineValue) throw UsageError(command_ + ": --" + name + " takes no value");
                flags_[name] = true;
                continue;
            }
            if (!inlineValue) {
                if (i + 1 >= args.size()) throw UsageError(command_ + ": --" + name + " needs a value <" + o->valueName + ">");
                value = args[++i];
            }
            values_[name] = value;
            continue;
        }
        positionals_.push_back(a);
    }
    size_t required = 0;
    for (const auto& p : pos_) required += p.required ? 1 : 0;
    if (positionals_.size() < required)
        throw UsageError(command_ + ": missing argument <" + pos_[positionals_.size()].name + "> (see " + command_ + " --help)");
    if (positionals_.size() > pos_.size())
        throw UsageError(command_ + ": unexpected argument '" + positionals_[pos_.size()] + "'");
    return true;
}

bool ArgParser::has(const std::string& name) const {
    if (values_.count(name)) return true;
    const Opt* o = find(name);
    return o && o->def.has_value();
}

std::optional<std::string> ArgParser::maybe(const std::string& name) const {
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
        os << "\n      " << o.help;
        if (o.def) os << " (default: " << *o.def << ")";
        os << "\n";
    }
    os << "  --help\n      show this help\n";
    return os.str();
}

} // namespace sma::cli
