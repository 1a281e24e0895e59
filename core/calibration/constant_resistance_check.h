#pragma once
// Is a recording what a noise calibration needs (thesis 4.3.3a): a known resistor in place of
// the wire at one constant voltage? Its resistance must then be a constant plus white noise.
// Three signs that it is not (each a warning, naming what was seen and what to record instead):
//  * the commanded voltage V_cmd_V takes more than one value, or the divider voltage V_T_V
//    (V_sma_V without it) spans more than 10 % of its median: a heating waveform was playing;
//  * R drifts: the least-squares line through R over the record moves by more than 4 of its
//    standard errors and by more than half the residual sd (a drift that size inflates the
//    variance by more than 2 %);
//  * R wanders: the von Neumann ratio mean((R_k+1 - R_k)^2) / var(R) is below 1, where white
//    noise gives 2 (so slow changes hold at least as much variance as the noise itself).
#include <string>
#include <vector>

#include "io/recording_data.h"

namespace sma::cal {

// R: the resistance samples in record order (NaN rows left out). Empty when nothing is suspect.
std::vector<std::string> constantResistanceWarnings(const Recording& rec, const std::vector<double>& R);

} // namespace sma::cal
