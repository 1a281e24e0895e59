#pragma once
// The heating voltage V(t) the operator designs (volts, seconds): the input u of
// the thesis's state equation (3.49 / 5.1). Each waveform is one of a few shapes
// (thesis 3.6.1.4, 4.3.3, 4.3.4, 4.4.5: ramps and holds, sine with offset,
// decaying sine, square/step), has a duration, and is hard-clamped to
// [0, Vmax]: the supply cannot sink current and Vmax protects the wire.
//
// A Waveform is a value type: copying shares the (immutable) point table of a
// pwl/csv waveform, and voltage(t) allocates nothing, so the simulation and the
// filters can call it every step. The JSON format is described in docs/waveforms.md.
#include "json/json_value.h"

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sma {

// The output range of the heating supply, and so the largest allowed Vmax.
inline constexpr double kSupplyMax_V = 20.0;
// Longest accepted waveform: a day of recording is far beyond any experiment and
// keeps sample() bounded.
inline constexpr double kMaxWaveformDuration_s = 86400.0;

// Invalid waveform description; the message names the field (or file and line) and the value.
struct WaveformError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Waveform {
public:
    enum class Kind { Constant, Square, Sine, DecayingSine, Triangle, Ramp, Pwl, Csv };
    // What the volts are across. Wire: the wire's terminals, the convention of the thesis's
    // chapter-3 simulations (u of 3.49) and of every builtin; a rig then sets its supply to
    // V·(R + R0)/R (4.2) from its latest R, so a waveform means the same on every rig.
    // WireR0: the supply's set-point across wire + R0, as commanded.
    enum class Across { Wire, WireR0 };
    using Point = std::pair<double, double>; // (t_s, V)

    // An empty waveform: 0 V, duration 0 s.
    Waveform() = default;

    // V(t) in volts, clamped to [0, vmax_V()]. Outside [0, duration_s()] (and for
    // NaN) it is 0 V: the run is over and the heater is off.
    double voltage(double t_s) const;
    double duration_s() const { return duration_s_; }
    double vmax_V() const { return vmax_V_; }
    const std::string& name() const { return name_; }
    const std::string& description() const { return description_; }
    Kind kind() const { return kind_; }
    Across across() const { return across_; }
    void setAcross(Across a) { across_ = a; }
    std::string type() const; // the JSON "type": "constant", "square", ...
    // The type's parameters, for display (e.g. {{"high_V", 6.2}, ...}); empty for pwl/csv.
    std::vector<std::pair<std::string, double>> parameters() const;
    // The pwl points or the csv table (empty for the other types).
    const std::vector<Point>& points() const;
    // csv only: the file the table was read from (as resolved against the base dir).
    const std::string& file() const { return file_; }

    void setName(std::string name) { name_ = std::move(name); }
    void setDescription(std::string d) { description_ = std::move(d); }

    // The JSON description (see docs/waveforms.md); fromJson(toJson()) reproduces voltage(t).
    json::Value toJson() const;
    // Throws WaveformError naming the field and value. A csv "file" that is relative
    // is resolved against baseDir (the folder of the JSON file it came from).
    static Waveform fromJson(const json::Value& v, const std::string& baseDir = "");

    // (t, V) at t = 0, dt, 2dt, ... and at duration_s() itself. Throws WaveformError
    // for dt_s <= 0 or more than 10 million samples.
    std::vector<std::pair<double, double>> sample(double dt_s) const;

    // Programmatic construction (validated like fromJson).
    static Waveform constant(double level_V, double duration_s, double vmax_V = kSupplyMax_V);
    static Waveform pwl(std::vector<Point> points, double duration_s, double vmax_V = kSupplyMax_V);

private:
    Kind kind_ = Kind::Constant;
    Across across_ = Across::Wire;
    std::string name_;
    std::string description_;
    std::string file_;
    double duration_s_ = 0.0;
    double vmax_V_ = kSupplyMax_V;
    std::array<double, 5> p_{}; // the type's parameters, in the order of its field table
    std::shared_ptr<const std::vector<Point>> table_;

    double unclamped(double t_s) const;
    void validate() const;
};

// w with every voltage (levels, amplitudes, points, Vmax) times factor > 0: the same shape for
// another wire (e.g. a shorter one at the same field strength V/L). A csv table becomes a pwl.
Waveform scaled(const Waveform& w, double factor);

// "wire" / "wire+R0", the JSON spelling; parse throws WaveformError naming the value.
const char* toString(Waveform::Across a);
Waveform::Across parseAcross(const std::string& s);

} // namespace sma
