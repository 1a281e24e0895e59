#include "widgets/plot/min_max_bucket.h"

#include <cmath>
#include <limits>

namespace sma::ui {

MinMaxBucket::MinMaxBucket(std::size_t columns)
    : mn_(columns), mx_(columns), iMn_(columns), iMx_(columns), first_(columns), second_(columns) {}

void MinMaxBucket::add(double t_s, const float* values) {
    if (rows_ == 0) {
        tFirst_ = t_s;
        for (std::size_t c = 0; c < mn_.size(); ++c) mn_[c] = mx_[c] = std::numeric_limits<float>::quiet_NaN();
    }
    tLast_ = t_s;
    for (std::size_t c = 0; c < mn_.size(); ++c) {
        const float v = values[c];
        if (std::isnan(v)) continue;
        if (std::isnan(mn_[c]) || v < mn_[c]) { mn_[c] = v; iMn_[c] = rows_; }
        if (std::isnan(mx_[c]) || v > mx_[c]) { mx_[c] = v; iMx_[c] = rows_; }
    }
    ++rows_;
}

void MinMaxBucket::emitTo(ColumnChunks& out) {
    if (rows_ == 0) return;
    for (std::size_t c = 0; c < mn_.size(); ++c) {
        const bool minFirst = iMn_[c] <= iMx_[c];
        first_[c] = minFirst ? mn_[c] : mx_[c];
        second_[c] = minFirst ? mx_[c] : mn_[c];
    }
    out.append(tFirst_, first_.data());
    out.append(tLast_, second_.data());
    rows_ = 0;
}

} // namespace sma::ui
