// sma_scpi_emulator: a programmable DC supply speaking SCPI on a pty, so the
// real SCPI driver is tested without hardware - including the ways real
// supplies misbehave.
//
//   sma_scpi_emulator [--slow MS] [--min-interval MS] [--drop-every N]
//                     [--load OHM] [--idn TEXT] [--no-ovp]
//
// stdout: "PTY <path>", then "STATE <volt> <curr> <out 0|1> <ocp 0|1> <tripped 0|1>" for each "state?"
// on stdin; "quit" (or EOF) ends it and closes the pty.
//   --slow MS          every reply comes MS late
//   --min-interval MS  commands arriving sooner than MS after the previous one are dropped
//                      (what many supplies do with a fast host)
//   --drop-every N     every N-th command is silently ignored
//   --load OHM         resistive load: current = V / load; with OCP on, a current above the
//                      CURR limit trips the output off and queues error -300
//   --no-ovp           VOLT:PROT is an undefined header (-113), like supplies without OVP
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>

namespace {

using Clock = std::chrono::steady_clock;

struct Supply {
    double volt = 0, curr = 1.0, ovp = 1e9;
    bool out = false, ocp = false, tripped = false;
    std::deque<std::string> errors;
    double load = 20.0;
    bool hasOvp = true;
    std::string idn = "SMA-Sim,PSU-1,0001,1.0";

    double current() const { return out ? volt / load : 0.0; }
    void checkProtection() {
        if (out && ocp && current() > curr + 1e-9) {
            out = false;
            tripped = true;
            errors.push_back("-300,\"Device-specific error; OCP tripped\"");
        }
        if (out && volt > ovp) {
            out = false;
            tripped = true;
            errors.push_back("-300,\"Device-specific error; OVP tripped\"");
        }
    }
};

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// Long SCPI forms to the short ones ("VOLTAGE" -> "VOLT").
std::string shortForm(std::string s) {
    const char* pairs[][2] = {{"VOLTAGE", "VOLT"}, {"CURRENT", "CURR"}, {"OUTPUT", "OUTP"},   {"MEASURE", "MEAS"},
                              {"SYSTEM", "SYST"},  {"ERROR", "ERR"},    {"PROTECTION", "PROT"}, {"STATE", "STAT"},
                              {"SOURCE:", ""},     {"SOUR:", ""}};
    for (auto& p : pairs) {
        std::size_t pos;
        while ((pos = s.find(p[0])) != std::string::npos) s.replace(pos, std::strlen(p[0]), p[1]);
    }
    return s;
}

bool number(const std::string& arg, double* v) {
    char* end = nullptr;
    *v = std::strtod(arg.c_str(), &end);
    return end != arg.c_str() && std::isfinite(*v);
}

bool onOff(const std::string& arg, bool* b) {
    if (arg == "ON" || arg == "1") return *b = true, true;
    if (arg == "OFF" || arg == "0") return *b = false, true;
    return false;
}

// Returns the reply for a query ("" for commands).
std::string execute(Supply& s, const std::string& line) {
    std::string cmd = shortForm(upper(line));
    std::string arg;
    const auto sp = cmd.find(' ');
    if (sp != std::string::npos) {
        arg = cmd.substr(sp + 1);
        cmd = cmd.substr(0, sp);
        arg.erase(0, arg.find_first_not_of(' '));
    }
    char buf[96];
    double v;
    bool b;
    if (cmd == "*IDN?") return s.idn;
    if (cmd == "*CLS") { s.errors.clear(); return ""; }
    if (cmd == "*RST") {
        Supply fresh;
        fresh.load = s.load;
        fresh.hasOvp = s.hasOvp;
        fresh.idn = s.idn;
        s = fresh;
        return "";
    }
    if (cmd == "VOLT" && number(arg, &v) && v >= 0 && v <= 20) { s.volt = v; s.checkProtection(); return ""; }
    if (cmd == "CURR" && number(arg, &v) && v >= 0 && v <= 10) { s.curr = v; s.checkProtection(); return ""; }
    if (cmd == "OUTP" && onOff(arg, &b)) { s.out = b; if (b) s.tripped = false; s.checkProtection(); return ""; }
    if (cmd == "VOLT:PROT" && s.hasOvp && number(arg, &v)) { s.ovp = v; s.checkProtection(); return ""; }
    if (cmd == "CURR:PROT:STAT" && onOff(arg, &b)) { s.ocp = b; s.checkProtection(); return ""; }
    if (cmd == "VOLT?") { std::snprintf(buf, sizeof buf, "%.4f", s.volt); return buf; }
    if (cmd == "CURR?") { std::snprintf(buf, sizeof buf, "%.4f", s.curr); return buf; }
    if (cmd == "OUTP?") return s.out ? "1" : "0";
    if (cmd == "MEAS:VOLT?") { std::snprintf(buf, sizeof buf, "%.4f", s.out ? s.volt : 0.0); return buf; }
    if (cmd == "MEAS:CURR?") { std::snprintf(buf, sizeof buf, "%.5f", s.current()); return buf; }
    if (cmd == "SYST:ERR?") {
        if (s.errors.empty()) return "+0,\"No error\"";
        std::string e = s.errors.front();
        s.errors.pop_front();
        return e;
    }
    if (!cmd.empty() && cmd.back() == '?') {
        s.errors.push_back("-113,\"Undefined header\"");
        return "";
    }
    s.errors.push_back(arg.empty() || cmd == "VOLT:PROT" ? "-113,\"Undefined header\"" : "-222,\"Data out of range\"");
    return "";
}

} // namespace

int main(int argc, char** argv) {
    Supply s;
    int slow_ms = 0, minInterval_ms = 0, dropEvery = 0;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : "0"; };
        if (a == "--slow") slow_ms = std::atoi(next());
        else if (a == "--min-interval") minInterval_ms = std::atoi(next());
        else if (a == "--drop-every") dropEvery = std::atoi(next());
        else if (a == "--load") s.load = std::atof(next());
        else if (a == "--idn") s.idn = next();
        else if (a == "--no-ovp") s.hasOvp = false;
        else {
            std::fprintf(stderr, "sma_scpi_emulator: unknown option %s\n", a.c_str());
            return 2;
        }
    }
    int master = -1, slave = -1;
    char name[128];
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) {
        std::perror("openpty");
        return 1;
    }
    termios tio{};
    tcgetattr(slave, &tio);
    cfmakeraw(&tio);
    tcsetattr(slave, TCSANOW, &tio);
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
    std::printf("PTY %s\n", name);
    std::fflush(stdout);

    std::string line, stdinLine;
    long commandNo = 0;
    auto last = Clock::now() - std::chrono::hours(1);
    struct Reply { Clock::time_point due; std::string text; };
    std::deque<Reply> replies;
    for (;;) {
        pollfd p[2] = {{master, POLLIN, 0}, {0, POLLIN, 0}};
        poll(p, 2, 2);
        if (p[1].revents & (POLLIN | POLLHUP)) {
            char c[256];
            ssize_t n = ::read(0, c, sizeof c);
            if (n <= 0) break;
            stdinLine.append(c, std::size_t(n));
            std::size_t nl;
            bool quit = false;
            while ((nl = stdinLine.find('\n')) != std::string::npos) {
                std::string cmd = stdinLine.substr(0, nl);
                stdinLine.erase(0, nl + 1);
                if (cmd == "quit") quit = true;
                else if (cmd == "state?") {
                    std::printf("STATE %.4f %.4f %d %d %d\n", s.volt, s.curr, int(s.out), int(s.ocp), int(s.tripped));
                    std::fflush(stdout);
                }
            }
            if (quit) break;
        }
        char buf[512];
        ssize_t n = ::read(master, buf, sizeof buf);
        for (ssize_t i = 0; i < n; ++i) {
            if (buf[i] == '\r') continue;
            if (buf[i] != '\n') {
                if (line.size() < 256) line.push_back(buf[i]);
                continue;
            }
            const auto now = Clock::now();
            const bool tooSoon = now - last < std::chrono::milliseconds(minInterval_ms);
            last = now;
            ++commandNo;
            const bool dropped = tooSoon || (dropEvery > 0 && commandNo % dropEvery == 0);
            if (!dropped && !line.empty()) {
                std::string r = execute(s, line);
                if (!r.empty()) replies.push_back({now + std::chrono::milliseconds(slow_ms), r + "\n"});
            }
            line.clear();
        }
        while (!replies.empty() && replies.front().due <= Clock::now()) {
            const std::string& r = replies.front().text;
            if (::write(master, r.data(), r.size()) < 0) {}
            replies.pop_front();
        }
    }
    ::close(master);
    ::close(slave);
    return 0;
}
