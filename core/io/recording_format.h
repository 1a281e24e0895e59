#pragma once
// The experiment recording format (CSV with a `# key: value` metadata header), version 1.
// docs/recording-format.md is the reference; other tools read these names, so they are stable:
// add new keys and columns, never re-purpose one; a rename (kRenamed) keeps the old name readable.
//
// Numbers are written with std::to_chars (shortest string that reads back to the same double, '.'
// decimal point, no grouping) and read with std::from_chars, so no locale setting can change them.
#include <array>
#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sma {

inline constexpr int kRecordingFormatVersion = 1;

// Ordered key/value pairs of the `# key: value` header lines. Unknown keys are kept.
using RecordingMetadata = std::vector<std::pair<std::string, std::string>>;

namespace recording_keys {
inline constexpr std::string_view formatVersion = "format_version"; // integer, 1
inline constexpr std::string_view appVersion = "app_version";
inline constexpr std::string_view startTimeUtc = "start_time_utc"; // ISO 8601, e.g. 2024-05-01T12:00:00.000Z
inline constexpr std::string_view params = "params";             // parameter set name or file
inline constexpr std::string_view system = "system";             // "spring" or "beam"
inline constexpr std::string_view waveform = "waveform";
inline constexpr std::string_view filter = "filter";             // estimator and its settings
inline constexpr std::string_view device = "device";
inline constexpr std::string_view event = "event"; // reserved: `# event: t=<s> <text>` lines are events
} // namespace recording_keys

namespace recording_columns {
// Measured (rig or simulator's virtual sensors). t_s is elapsed seconds since start_time_utc.
inline constexpr std::string_view time = "t_s";
inline constexpr std::string_view voltageCommand = "V_cmd_V";    // commanded supply voltage
inline constexpr std::string_view voltageTotal = "V_T_V";        // voltage across the divider
inline constexpr std::string_view voltageSma = "V_sma_V";        // voltage across the wire
inline constexpr std::string_view resistanceMeasured = "R_meas_ohm";
inline constexpr std::string_view displacementMeasured = "delta_meas_mm"; // laser, zeroed at start (4.1)
// Simulator truth.
inline constexpr std::string_view temperatureTrue = "T_true_C";
inline constexpr std::string_view stressTrue = "sigma_true_MPa";
inline constexpr std::string_view xiTrue = "xi_true";
inline constexpr std::string_view xiSTrue = "xiS_true";
inline constexpr std::string_view resistanceTrue = "R_true_ohm";
inline constexpr std::string_view displacementTrue = "delta_true_mm";

inline constexpr std::array<std::string_view, 6> measured{time, voltageCommand, voltageTotal,
                                                          voltageSma, resistanceMeasured, displacementMeasured};
inline constexpr std::array<std::string_view, 6> truth{temperatureTrue, stressTrue, xiTrue,
                                                       xiSTrue, resistanceTrue, displacementTrue};

// Columns renamed so that every name ends in its unit (issue 24; docs/recording-format.md): the
// reader gives an old file's column its new name, so recordings written before still open.
struct RenamedColumn {
    std::string_view before, now;
};
inline constexpr RenamedColumn kRenamed[] = {
    {"nis", "nis_1"},           {"P_T", "P_T_C2"},           {"P_sigma", "P_sigma_MPa2"},
    {"dTtr_C_est", "dTtr_est_C"}, {"dTtr_C_sd", "dTtr_sd_C"}, {"Rs_ohm_est", "Rs_est_ohm"},
    {"Rs_ohm_sd", "Rs_sd_ohm"}, {"alpha1_est", "alpha1_est_per_C"}, {"alpha1_sd", "alpha1_sd_per_C"}};
} // namespace recording_columns

// The current name of a column (the new one of a renamed column, else name itself).
std::string_view currentColumnName(std::string_view name);

// The column of an estimator's learned parameter (Estimator::parameterNames()) in `estimate
// --out`: role "est" or "sd" goes before the parameter's unit, so the unit stays last:
// dTtr_C -> dTtr_est_C, Rs_ohm -> Rs_sd_ohm, alpha1 (1/°C) -> alpha1_est_per_C, h_scale -> h_scale_est.
std::string parameterColumn(std::string_view parameter, std::string_view role);

// "YYYY-MM-DDThh:mm:ss.sssZ" (UTC, milliseconds).
std::string formatUtcTimestamp(std::chrono::system_clock::time_point t);

// The standard header, in the documented order; empty fields are left out.
struct RecordingInfo {
    std::string appVersion;
    std::chrono::system_clock::time_point start = std::chrono::system_clock::now();
    std::string params, system, waveform, filter, device;
};
RecordingMetadata makeRecordingMetadata(const RecordingInfo& info);

// A number in a metadata value (noise_R_ohm, the filter's q and r, ...): the shortest text that
// reads back to the same double, as in the rows, so every writer spells a header alike.
std::string formatMetadataNumber(double v);
// The `filter` key's value: "selfsense (q 1e-06, r 0.0025)".
std::string filterDescription(const std::string& name, double q, double r);

// Longest text formatRecordingNumber can produce ("-2.2250738585072014e-308").
inline constexpr std::size_t kMaxRecordingNumberChars = 24;

// Writes v into [first, last) (needs kMaxRecordingNumberChars), returns the end. NaN is "nan",
// infinities "inf"/"-inf"; finite values round-trip exactly.
char* formatRecordingNumber(char* first, char* last, double v);

// Parses one cell: surrounding blanks and one pair of double quotes are ignored, an empty cell is
// NaN, "nan"/"inf"/"-inf" (any case) and a leading '+' are accepted. The whole cell must be used.
enum class NumberParse { Ok, NotANumber, OutOfRange };
NumberParse parseRecordingNumber(std::string_view cell, double& out);

} // namespace sma
