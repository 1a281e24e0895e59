#include "widgets/plot/sample_table.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace sma::ui {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A power of two in [2, kChunkRows]: buckets then tile a chunk exactly, so folding a chunk
// leaves no half-filled bucket (rows that would be in neither part of the table).
std::size_t bucketSize(std::size_t rows) {
    return std::bit_floor(std::clamp<std::size_t>(rows, 2, ColumnChunks::kChunkRows));
}
} // namespace

SampleTable::SampleTable(std::vector<std::string> columns, Retention retention)
    : columns_(std::move(columns)), history_(columns_.size()), full_(columns_.size()), bucket_(columns_.size()),
      bucketRows_(2), row_(columns_.size()) {
    setRetention(retention);
}

void SampleTable::setRetention(const Retention& r) {
    retention_ = r;
    // Merging halves the history, so it must hold at least a few buckets.
    retention_.historyRows = std::max<std::size_t>(retention_.historyRows, 4 * kChunkRows);
    clear();
}

int SampleTable::columnIndex(std::string_view name) const {
    for (std::size_t i = 0; i < columns_.size(); ++i)
        if (columns_[i] == name) return int(i);
    return -1;
}

void SampleTable::append(double t_s, std::span<const double> values) {
    for (std::size_t c = 0; c < row_.size(); ++c) row_[c] = c < values.size() ? float(values[c]) : kNaN;
    full_.append(t_s, row_.data());
    ++appended_;
    ++version_;
    // The oldest chunk is folded once all of it is older than the full-resolution span (it
    // is full whenever a newer chunk exists), or when the row cap is reached.
    while (full_.chunkCount() > 1 &&
           (full_.size() > retention_.maxFullRows || full_.time(kChunkRows - 1) < t_s - retention_.fullSpan_s))
        foldOldestChunk();
}

void SampleTable::foldOldestChunk() {
    for (std::size_t i = 0; i < kChunkRows; ++i) {
        for (std::size_t c = 0; c < row_.size(); ++c) row_[c] = full_.value(i, c);
        bucket_.add(full_.time(i), row_.data());
        if (bucket_.rows() == bucketRows_) bucket_.emitTo(history_);
    }
    full_.dropFrontChunk();
    if (history_.size() > retention_.historyRows) mergeHistory();
}

void SampleTable::mergeHistory() {
    // Two adjacent buckets (four rows) become one; each keeps its extremes in their order.
    ColumnChunks merged(columns_.size());
    MinMaxBucket pair(columns_.size());
    for (std::size_t i = 0; i < history_.size(); ++i) {
        for (std::size_t c = 0; c < row_.size(); ++c) row_[c] = history_.value(i, c);
        pair.add(history_.time(i), row_.data());
        if (pair.rows() == 4) pair.emitTo(merged);
    }
    pair.emitTo(merged); // an odd last bucket stays as it was
    history_ = std::move(merged);
    // New history at the merged resolution, so its rows keep arriving at the same density.
    bucketRows_ = std::min(2 * bucketRows_, kChunkRows);
}

void SampleTable::clear() {
    history_.clear();
    full_.clear();
    bucket_ = MinMaxBucket(columns_.size());
    bucketRows_ = bucketSize(retention_.firstBucketRows);
    appended_ = 0;
    ++version_;
}

std::size_t SampleTable::lowerBound(double t_s) const {
    if (!history_.empty() && history_.lastTime() >= t_s) return history_.lowerBound(t_s);
    return history_.size() + full_.lowerBound(t_s);
}

std::size_t SampleTable::nearest(double t_s) const {
    if (empty()) return 0;
    const std::size_t i = lowerBound(t_s);
    if (i == 0) return 0;
    if (i >= size()) return size() - 1;
    return (t_s - time(i - 1) <= time(i) - t_s) ? i - 1 : i;
}

void SampleTable::minMax(int col, std::size_t a, std::size_t b, float& mn, float& mx) const {
    mn = mx = kNaN;
    b = std::min(b, size());
    if (a >= b || col < 0 || col >= columnCount()) return;
    const std::size_t h = history_.size(), c = std::size_t(col);
    if (a < h) history_.minMax(c, a, std::min(b, h), mn, mx);
    if (b > h) full_.minMax(c, std::max(a, h) - h, b - h, mn, mx);
}

} // namespace sma::ui
