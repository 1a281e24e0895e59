#pragma once
// A columnar store of streamed samples for the live views: one time column (s) and N float
// value columns, kept in fixed-size chunks. When the capacity is reached the oldest chunk is
// dropped, so memory stays bounded on sessions of any length (an 8-hour run at 100 Hz fits in
// the default capacity) and appending never moves old data. Each chunk also keeps the min/max
// of every column per group of kSummaryRows rows: decimating hours of data for one frame reads
// the summaries, not every sample (min_max_decimator.h).
//
// Not thread-safe: the GUI thread appends (from the blocks the session hands over) and draws.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sma::ui {

class SampleTable {
public:
    static constexpr std::size_t kChunkRows = 16384;
    static constexpr std::size_t kSummaryRows = 64;
    static constexpr std::size_t kDefaultCapacityRows = 3'000'000; // 8.3 h at 100 Hz

    explicit SampleTable(std::vector<std::string> columns, std::size_t capacityRows = kDefaultCapacityRows);

    const std::vector<std::string>& columns() const { return columns_; }
    int columnCount() const { return int(columns_.size()); }
    int columnIndex(std::string_view name) const; // -1 if absent

    // values has one entry per column (NaN: no value). Time must not decrease.
    void append(double t_s, std::span<const double> values);
    void clear();

    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    double time(std::size_t i) const { return chunk(i).t[i % kChunkRows]; }
    float value(std::size_t i, int col) const { return chunk(i).v[std::size_t(col) * kChunkRows + i % kChunkRows]; }
    double firstTime() const { return empty() ? 0.0 : time(0); }
    double lastTime() const { return empty() ? 0.0 : time(size_ - 1); }
    // First row with time >= t (size() if none).
    std::size_t lowerBound(double t_s) const;
    // The row whose time is closest to t (size() if empty).
    std::size_t nearest(double t_s) const;

    // Min and max of column col over rows [a, b) (NaNs skipped; both NaN if none), using the
    // per-group summaries for whole groups.
    void minMax(int col, std::size_t a, std::size_t b, float& mn, float& mx) const;

    // Changes on every append/clear, so views redraw only when something changed.
    std::uint64_t version() const { return version_; }
    std::uint64_t droppedRows() const { return dropped_; } // rows lost to the capacity bound
    std::size_t capacityRows() const { return capacity_; }

private:
    struct Chunk {
        std::vector<double> t;  // kChunkRows
        std::vector<float> v;   // column-major: col * kChunkRows + row
        std::vector<float> mn, mx; // col * groups + group
        std::size_t rows = 0;
    };
    const Chunk& chunk(std::size_t i) const { return *chunks_[i / kChunkRows]; }
    void scanRows(int col, std::size_t a, std::size_t b, float& mn, float& mx) const;

    std::vector<std::string> columns_;
    std::size_t capacity_;
    std::deque<std::unique_ptr<Chunk>> chunks_;
    std::size_t size_ = 0;
    std::uint64_t version_ = 0;
    std::uint64_t dropped_ = 0;
};

} // namespace sma::ui
