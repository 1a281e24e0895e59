#pragma once
// The storage under SampleTable: one time column (s) and N float value columns in
// fixed-size chunks, so appending never moves old data and the oldest chunk can be dropped
// whole. Each chunk also keeps the min/max of every column per group of kSummaryRows rows:
// decimating hours of data for one frame reads the summaries, not every sample.
// Rows are numbered from the oldest chunk's first row; chunks always start full from row 0
// (only whole chunks are dropped), so row i is in group i / kSummaryRows.
#include <cstddef>
#include <deque>
#include <memory>
#include <vector>

namespace sma::ui {

class ColumnChunks {
public:
    static constexpr std::size_t kChunkRows = 16384;
    static constexpr std::size_t kSummaryRows = 64;

    explicit ColumnChunks(std::size_t columns) : columns_(columns) {}

    // values: columnCount() entries (NaN: no value). Time must not decrease.
    void append(double t_s, const float* values);
    void dropFrontChunk(); // the oldest chunk (a full one unless it is the only one)
    void clear();

    std::size_t columnCount() const { return columns_; }
    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    std::size_t chunkCount() const { return chunks_.size(); }
    double time(std::size_t i) const { return chunk(i).t[i % kChunkRows]; }
    float value(std::size_t i, std::size_t col) const { return chunk(i).v[col * kChunkRows + i % kChunkRows]; }
    double lastTime() const { return time(size_ - 1); }
    std::size_t lowerBound(double t_s) const; // first row with time >= t (size() if none)
    // Min and max of column col over rows [a, b), NaNs skipped; mn/mx are only lowered/raised
    // (start them at NaN), so the caller can combine ranges.
    void minMax(std::size_t col, std::size_t a, std::size_t b, float& mn, float& mx) const;

private:
    struct Chunk {
        std::vector<double> t;     // kChunkRows
        std::vector<float> v;      // column-major: col * kChunkRows + row
        std::vector<float> mn, mx; // col * groups + group
        std::size_t rows = 0;
    };
    const Chunk& chunk(std::size_t i) const { return *chunks_[i / kChunkRows]; }
    void scanRows(std::size_t col, std::size_t a, std::size_t b, float& mn, float& mx) const;

    std::size_t columns_;
    std::deque<std::unique_ptr<Chunk>> chunks_;
    std::unique_ptr<Chunk> spare_; // the last dropped chunk, reused by the next append
    std::size_t size_ = 0;
};

} // namespace sma::ui
