#pragma once
// Reduces a run of consecutive rows (a bucket) to two rows for SampleTable's decimated
// history: per column the minimum and the maximum of the bucket, the one that occurred first
// in the first row (at the bucket's first time) and the other in the second (at its last
// time). Any range of whole buckets so keeps the exact extremes of the raw rows, and a line
// through the two rows rises or falls as the data did, so peaks stay visible.
#include <cstddef>
#include <vector>

#include "widgets/plot/column_chunks.h"

namespace sma::ui {

class MinMaxBucket {
public:
    explicit MinMaxBucket(std::size_t columns);

    void add(double t_s, const float* values);
    std::size_t rows() const { return rows_; }
    // Appends the bucket's two rows to out (nothing if it is empty) and starts a new bucket.
    void emitTo(ColumnChunks& out);

private:
    std::size_t rows_ = 0;
    double tFirst_ = 0, tLast_ = 0;
    std::vector<float> mn_, mx_;
    std::vector<std::size_t> iMn_, iMx_; // the row within the bucket of each extreme
    std::vector<float> first_, second_;
};

} // namespace sma::ui
