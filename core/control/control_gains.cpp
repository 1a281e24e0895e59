#include "control/control_gains.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "io/input_file.h"

namespace sma::ctrl {

namespace {
struct Field {
    const char* name;
    double ControlGains::*member;
    double lo, hi;  // the accepted range (inclusive)
};
// One table for the reader, the writer and the checks, so a name cannot differ between them.
const Field kFields[] = {
    {"Kp_V_per_mm", &ControlGains::Kp_V_per_mm, 0.0, 100.0},
    {"Ki_V_per_mm_s", &ControlGains::Ki_V_per_mm_s, 0.0, 100.0},
    {"Kd_V_s_per_mm", &ControlGains::Kd_V_s_per_mm, 0.0, 100.0},
    {"derivative_tau_s", &ControlGains::derivativeTau_s, 1e-3, 10.0},
    {"tracking_tau_s", &ControlGains::trackingTau_s, 1e-3, 100.0},
    {"feed_forward", &ControlGains::feedForward, 0.0, 1.0},
    {"reference_rate_mm_per_s", &ControlGains::referenceRate_mm_per_s, 0.0, 1000.0},
    {"branch_blend_mm", &ControlGains::branchBlend_mm, 0.0, 1000.0},
    {"feed_forward_adapt", &ControlGains::feedForwardAdapt, 0.0, 1.0},
    {"feed_forward_adapt_tau_s", &ControlGains::feedForwardAdaptTau_s, 0.01, 1000.0},
    {"hold_after_s", &ControlGains::holdAfter_s, 0.0, 1000.0},
    {"hold_enter_mm", &ControlGains::holdEnter_mm, 0.0, 1000.0},
    {"hold_band_sd", &ControlGains::holdBand_sd, 0.0, 100.0},
    {"band_limit_mm", &ControlGains::bandLimit_mm, 1e-3, 1e3},
    {"unhealthy_for_s", &ControlGains::unhealthyFor_s, 0.0, 60.0},
    {"nis_limit", &ControlGains::nisLimit, 0.0, 1e6},
};

std::string number(double x) {
    std::ostringstream os;
    os.imbue(std::locale::classic());
    os << x;
    return os.str();
}
} // namespace

json::Value ControlGains::toJson() const {
    json::Value v;
    v.set("format", "smasense-gains");
    for (const Field& f : kFields) v.set(f.name, this->*f.member);
    return v;
}

std::vector<std::string> ControlGains::problems() const {
    std::vector<std::string> out;
    for (const Field& f : kFields) {
        const double x = this->*f.member;
        if (!(x >= f.lo && x <= f.hi))
            out.push_back(std::string(f.name) + " (" + number(x) + ") must be in [" + number(f.lo) + ", " +
                          number(f.hi) + "]");
    }
    return out;
}

ControlGains ControlGains::fromJson(const json::Value& v, const std::string& where) {
    if (!v.isObject()) throw std::invalid_argument(where + ": must be a JSON object");
    ControlGains g;
    for (const auto& [key, val] : v.asObject()) {
        if (key == "format") {
            if (!val.isString() || val.asString() != "smasense-gains")
                throw std::invalid_argument(where + ".format: must be \"smasense-gains\"");
            continue;
        }
        const Field* f = nullptr;
        for (const Field& c : kFields)
            if (key == c.name) f = &c;
        if (!f) {
            std::string names;
            for (const Field& c : kFields) names += (names.empty() ? "" : ", ") + std::string(c.name);
            throw std::invalid_argument(where + "." + key + ": unknown field (fields: " + names + ")");
        }
        if (!val.isNumber()) throw std::invalid_argument(where + "." + key + ": must be a number");
        g.*(f->member) = val.asNumber();
    }
    if (const auto p = g.problems(); !p.empty()) throw std::invalid_argument(where + "." + p.front());
    return g;
}

ControlGains loadGains(const std::string& path) {
    const json::Value v = json::parseFile(path, InputKind::ControlGains);
    return ControlGains::fromJson(v, path);
}

void saveGains(const std::string& path, const ControlGains& g) { json::writeFile(path, g.toJson()); }

} // namespace sma::ctrl
