#include "widgets/plot/sample_table.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sma::ui {

namespace {
constexpr std::size_t kGroups = SampleTable::kChunkRows / SampleTable::kSummaryRows;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
} // namespace

SampleTable::SampleTable(std::vector<std::string> columns, std::size_t capacityRows)
    : columns_(std::move(columns)), capacity_(std::max(capacityRows, 2 * kChunkRows)) {}

int SampleTable::columnIndex(std::string_view name) const {
    for (std::size_t i = 0; i < columns_.size(); ++i)
        if (columns_[i] == name) return int(i);
    return -1;
}

void SampleTable::append(double t_s, std::span<const double> values) {
    if (chunks_.empty() || chunks_.back()->rows == kChunkRows) {
        if (size_ + kChunkRows > capacity_ && !chunks_.empty()) {
            // Drop the oldest chunk: the newest data always fits.
            dropped_ += chunks_.front()->rows;
            size_ -= chunks_.front()->rows;
            auto reuse = std::move(chunks_.front());
            chunks_.pop_front();
            reuse->rows = 0;
            chunks_.push_back(std::move(reuse));
        } else {
            auto c = std::make_unique<Chunk>();
            const std::size_t nc = columns_.size();
            c->t.resize(kChunkRows);
            c->v.resize(nc * kChunkRows, kNaN);
            c->mn.resize(nc * kGroups, kNaN);
            c->mx.resize(nc * kGroups, kNaN);
            chunks_.push_back(std::move(c));
        }
    }
    Chunk& c = *chunks_.back();
    const std::size_t r = c.rows;
    const std::size_t g = r / kSummaryRows;
    c.t[r] = t_s;
    const std::size_t nc = columns_.size();
    for (std::size_t col = 0; col < nc; ++col) {
        const float v = col < values.size() ? float(values[col]) : kNaN;
        c.v[col * kChunkRows + r] = v;
        float& mn = c.mn[col * kGroups + g];
        float& mx = c.mx[col * kGroups + g];
        if (r % kSummaryRows == 0) mn = mx = kNaN; // a reused chunk starts its groups afresh
        if (!std::isnan(v)) {
            if (std::isnan(mn) || v < mn) mn = v;
            if (std::isnan(mx) || v > mx) mx = v;
        }
    }
    ++c.rows;
    ++size_;
    ++version_;
}

void SampleTable::clear() {
    chunks_.clear();
    size_ = 0;
    dropped_ = 0;
    ++version_;
}

std::size_t SampleTable::lowerBound(double t_s) const {
    std::size_t lo = 0, hi = size_;
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (time(mid) < t_s) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

std::size_t SampleTable::nearest(double t_s) const {
    if (empty()) return 0;
    const std::size_t i = lowerBound(t_s);
    if (i == 0) return 0;
    if (i >= size_) return size_ - 1;
    return (t_s - time(i - 1) <= time(i) - t_s) ? i - 1 : i;
}

void SampleTable::scanRows(int col, std::size_t a, std::size_t b, float& mn, float& mx) const {
    for (std::size_t i = a; i < b; ++i) {
        const float v = value(i, col);
        if (std::isnan(v)) continue;
        if (std::isnan(mn) || v < mn) mn = v;
        if (std::isnan(mx) || v > mx) mx = v;
    }
}

void SampleTable::minMax(int col, std::size_t a, std::size_t b, float& mn, float& mx) const {
    mn = mx = kNaN;
    b = std::min(b, size_);
    if (a >= b) return;
    // Chunks always start full from row 0, so global row i is group i / kSummaryRows.
    std::size_t i = a;
    const std::size_t firstWhole = (a + kSummaryRows - 1) / kSummaryRows * kSummaryRows;
    if (firstWhole >= b) {
        scanRows(col, a, b, mn, mx);
        return;
    }
    scanRows(col, a, firstWhole, mn, mx);
    i = firstWhole;
    for (; i + kSummaryRows <= b; i += kSummaryRows) {
        const Chunk& c = chunk(i);
        const std::size_t g = (i % kChunkRows) / kSummaryRows;
        const float gm = c.mn[std::size_t(col) * kGroups + g];
        const float gx = c.mx[std::size_t(col) * kGroups + g];
        if (!std::isnan(gm) && (std::isnan(mn) || gm < mn)) mn = gm;
        if (!std::isnan(gx) && (std::isnan(mx) || gx > mx)) mx = gx;
    }
    scanRows(col, i, b, mn, mx);
}

} // namespace sma::ui
