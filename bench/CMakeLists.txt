# Google Benchmark executables: speed targets are checked here, never by timed unit tests.
find_package(benchmark REQUIRED)
sma_system_includes(benchmark::benchmark benchmark::benchmark_main)
file(GLOB SMA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(smasense-bench ${SMA_BENCH_SOURCES})
target_link_libraries(smasense-bench PRIVATE smacore sma_warnings benchmark::benchmark benchmark::benchmark_main)
