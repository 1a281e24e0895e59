#pragma once
// Runs fn(worker, i) for every i in [0, count) on up to `workers` threads, the calling one
// included (worker 0). Indices are handed out one at a time (std::atomic), so uneven items
// balance; the first exception any call throws stops the handing out and is rethrown here
// after every thread has joined (a throw escaping a std::thread would terminate the program).
// Used by the heat fit, the Nelder-Mead batches and the Bayes oracle: pure C++, no Qt.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace sma::numerics {

template <class Fn>
void parallelFor(std::size_t workers, std::size_t count, Fn&& fn) {
    const std::size_t nThreads = std::min(std::max<std::size_t>(1, workers), count);
    if (nThreads <= 1) {
        for (std::size_t i = 0; i < count; ++i) fn(std::size_t{0}, i);
        return;
    }
    std::atomic<std::size_t> next{0};
    std::mutex mu;
    std::exception_ptr error;
    auto run = [&](std::size_t w) {
        try {
            for (std::size_t i; (i = next.fetch_add(1)) < count;) fn(w, i);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mu);
            if (!error) error = std::current_exception();
            next = count;
        }
    };
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < nThreads; ++t) pool.emplace_back(run, t);
    run(0);
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

} // namespace sma::numerics
