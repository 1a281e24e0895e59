// Cost of the input checks of issue 20: a JSON object's repeated-key check must stay linear in the
// number of keys (it was quadratic: 15 s for 100 k columns), and a recording line beyond the 32 MB
// limit must be refused before it is built. Per-key and per-byte figures, so a ratio between the
// sizes shows the growth.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/recording_reader.h"
#include "json/json_value.h"

static void BM_JsonRepeatedKeyCheck(benchmark::State& st) {
    const int n = int(st.range(0));
    std::string text = "{";
    for (int i = 0; i < n; ++i) text += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
    text += ",\"k5\":1}";
    for (auto _ : st) {
        try {
            sma::json::parse(text);
        } catch (const sma::json::ParseError& e) {
            benchmark::DoNotOptimize(e.what());
        }
    }
    st.counters["per_key"] = benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate |
                                                               benchmark::Counter::kInvert);
}
BENCHMARK(BM_JsonRepeatedKeyCheck)->Arg(10000)->Arg(100000)->Arg(300000)->Arg(1000000)->Unit(benchmark::kMillisecond);

static void BM_RefuseA33MBRecordingLine(benchmark::State& st) {
    const auto path = std::filesystem::temp_directory_path() / "smasense-bench-long-line.csv";
    {
        std::ofstream f(path, std::ios::binary);
        f << "t_s\n" << std::string(33u << 20, '1');
    }
    for (auto _ : st) {
        try {
            sma::readRecording(path.string());
        } catch (const std::exception& e) {
            benchmark::DoNotOptimize(e.what());
        }
    }
    std::filesystem::remove(path);
}
BENCHMARK(BM_RefuseA33MBRecordingLine)->Unit(benchmark::kMillisecond);
