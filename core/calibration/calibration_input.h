#pragma once
// Checks shared by the calibration workflows on their input columns, so every workflow
// rejects bad data with the same kind of message: the file, the column and the data row
// ("pairs.csv: column delta_mm, data row 4: not a finite number"). Data rows count from 1
// after the header (the reader does not keep file line numbers per row).
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "io/recording_data.h"

namespace sma::cal {

// The column, or a RecordingError naming the file, the missing column and the columns it has.
const std::vector<double>& requireColumn(const Recording& rec, std::string_view name);

// The first of the candidates the recording has; RecordingError listing the choices otherwise.
std::string_view firstPresentColumn(const Recording& rec, std::initializer_list<std::string_view> candidates,
                                    const std::string& purpose);

// std::invalid_argument naming the source, column and data row of the first non-finite value.
void requireFinite(const std::vector<double>& v, std::string_view column, const std::string& source);

// std::invalid_argument when there are fewer than n values ("needs at least 3 points, has 2").
void requireAtLeast(std::size_t have, std::size_t n, std::string_view what, const std::string& source);

// std::invalid_argument when every value is the same (a fit needs spread).
void requireNotConstant(const std::vector<double>& v, std::string_view column, const std::string& source);

} // namespace sma::cal
