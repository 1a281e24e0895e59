#include "widgets/plot/column_chunks.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sma::ui {

namespace {
constexpr std::size_t kGroups = ColumnChunks::kChunkRows / ColumnChunks::kSummaryRows;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void widen(float v, float& mn, float& mx) {
    if (std::isnan(v)) return;
    if (std::isnan(mn) || v < mn) mn = v;
    if (std::isnan(mx) || v > mx) mx = v;
}
} // namespace

void ColumnChunks::append(double t_s, const float* values) {
    if (chunks_.empty() || chunks_.back()->rows == kChunkRows) {
        std::unique_ptr<Chunk> c = std::move(spare_);
        if (!c) {
            c = std::make_unique<Chunk>();
            c->t.resize(kChunkRows);
            c->v.resize(columns_ * kChunkRows, kNaN);
            c->mn.resize(columns_ * kGroups, kNaN);
            c->mx.resize(columns_ * kGroups, kNaN);
        }
        c->rows = 0;
        chunks_.push_back(std::move(c));
    }
    Chunk& c = *chunks_.back();
    const std::size_t r = c.rows;
    const std::size_t g = r / kSummaryRows;
    c.t[r] = t_s;
    for (std::size_t col = 0; col < columns_; ++col) {
        const float v = values[col];
        c.v[col * kChunkRows + r] = v;
        float& mn = c.mn[col * kGroups + g];
        float& mx = c.mx[col * kGroups + g];
        if (r % kSummaryRows == 0) mn = mx = kNaN; // a reused chunk starts its groups afresh
        widen(v, mn, mx);
    }
    ++c.rows;
    ++size_;
}

void ColumnChunks::dropFrontChunk() {
    if (chunks_.empty()) return;
    size_ -= chunks_.front()->rows;
    spare_ = std::move(chunks_.front());
    chunks_.pop_front();
}

void ColumnChunks::clear() {
    chunks_.clear();
    spare_.reset();
    size_ = 0;
}

std::size_t ColumnChunks::lowerBound(double t_s) const {
    std::size_t lo = 0, hi = size_;
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (time(mid) < t_s) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

void ColumnChunks::scanRows(std::size_t col, std::size_t a, std::size_t b, float& mn, float& mx) const {
    for (std::size_t i = a; i < b; ++i) widen(value(i, col), mn, mx);
}

void ColumnChunks::minMax(std::size_t col, std::size_t a, std::size_t b, float& mn, float& mx) const {
    b = std::min(b, size_);
    if (a >= b) return;
    const std::size_t firstWhole = (a + kSummaryRows - 1) / kSummaryRows * kSummaryRows;
    if (firstWhole >= b) {
        scanRows(col, a, b, mn, mx);
        return;
    }
    scanRows(col, a, firstWhole, mn, mx);
    std::size_t i = firstWhole;
    for (; i + kSummaryRows <= b; i += kSummaryRows) {
        const Chunk& c = chunk(i);
        const std::size_t g = (i % kChunkRows) / kSummaryRows;
        widen(c.mn[col * kGroups + g], mn, mx);
        widen(c.mx[col * kGroups + g], mn, mx);
    }
    scanRows(col, i, b, mn, mx);
}

} // namespace sma::ui
