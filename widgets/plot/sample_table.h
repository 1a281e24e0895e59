#pragma once
// A columnar store of streamed samples for the live views: one time column (s) and N float
// value columns, with bounded memory on sessions of any length. The newest rows are kept at
// full resolution (at least Retention::fullSpan_s, twice the longest finite time window the
// views offer, so nothing changes within what a view shows while it follows the run); older
// rows are folded into a decimated history: every bucket of rows becomes two rows holding
// each column's minimum and maximum in the order they occurred (min_max_bucket.h), so peaks
// and the envelope of the whole run stay visible in "all" and in zoomed-out views. When the
// history is full its buckets are merged pairwise (twice as coarse, the same extremes): the
// whole session stays in the table within a fixed number of rows. Readers see one sequence
// of rows: history rows first, then the full-resolution ones.
//
// Not thread-safe: the GUI thread appends (from the blocks the session hands over) and draws.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "widgets/plot/column_chunks.h"
#include "widgets/plot/min_max_bucket.h"

namespace sma::ui {

struct Retention {
    // Full resolution over at least this much of the newest data: 2 x the 600 s window.
    double fullSpan_s = 1200.0;
    // ...but never more rows than this (1 M rows: 17 min at 1 kHz; ~50 MB for ten columns).
    std::size_t maxFullRows = 64 * ColumnChunks::kChunkRows;
    // The decimated history's fixed cap (buckets of 64 rows at first: 23 h at 100 Hz before
    // the first merge).
    std::size_t historyRows = 16 * ColumnChunks::kChunkRows;
    std::size_t firstBucketRows = 64;
    // Everything at full resolution (offline analysis: the recording is in memory anyway).
    static Retention keepAll() {
        Retention r;
        r.fullSpan_s = std::numeric_limits<double>::infinity();
        r.maxFullRows = std::numeric_limits<std::size_t>::max();
        return r;
    }
};

class SampleTable {
public:
    static constexpr std::size_t kChunkRows = ColumnChunks::kChunkRows;
    static constexpr std::size_t kSummaryRows = ColumnChunks::kSummaryRows;

    explicit SampleTable(std::vector<std::string> columns, Retention retention = {});

    const std::vector<std::string>& columns() const { return columns_; }
    int columnCount() const { return int(columns_.size()); }
    int columnIndex(std::string_view name) const; // -1 if absent

    // values has one entry per column (NaN: no value). Time must not decrease.
    void append(double t_s, std::span<const double> values);
    void clear();
    void setRetention(const Retention& r); // clears: the bound applies from the first row

    std::size_t size() const { return history_.size() + full_.size(); }
    bool empty() const { return size() == 0; }
    double time(std::size_t i) const {
        const std::size_t h = history_.size();
        return i < h ? history_.time(i) : full_.time(i - h);
    }
    float value(std::size_t i, int col) const {
        const std::size_t h = history_.size();
        return i < h ? history_.value(i, std::size_t(col)) : full_.value(i - h, std::size_t(col));
    }
    double firstTime() const { return empty() ? 0.0 : time(0); }
    double lastTime() const { return empty() ? 0.0 : time(size() - 1); }
    // First row with time >= t (size() if none).
    std::size_t lowerBound(double t_s) const;
    // The row whose time is closest to t (size() if empty).
    std::size_t nearest(double t_s) const;

    // Min and max of column col over rows [a, b) (NaNs skipped; both NaN if none), using the
    // per-group summaries for whole groups.
    void minMax(int col, std::size_t a, std::size_t b, float& mn, float& mx) const;

    // Changes on every append/clear, so views redraw only when something changed.
    std::uint64_t version() const { return version_; }

    // The bound: rows [0, historyRows()) are the decimated history, each pair of them the
    // extremes of bucketRows() or fewer raw rows (the raw rows per history bucket of the
    // newest history); rows from historyRows() on are raw samples.
    std::size_t historyRows() const { return history_.size(); }
    std::size_t fullRows() const { return full_.size(); }
    std::size_t bucketRows() const { return bucketRows_; }
    std::uint64_t appendedRows() const { return appended_; } // raw rows since clear()
    const Retention& retention() const { return retention_; }

private:
    void foldOldestChunk();
    void mergeHistory();

    std::vector<std::string> columns_;
    Retention retention_;
    ColumnChunks history_;
    ColumnChunks full_;
    MinMaxBucket bucket_;
    std::size_t bucketRows_;
    std::vector<float> row_; // append's conversion buffer
    std::uint64_t version_ = 0;
    std::uint64_t appended_ = 0;
};

} // namespace sma::ui
