# Google Benchmark executables: speed targets are checked here, never by timed unit tests.
find_package(benchmark REQUIRED)
sma_system_includes(benchmark::benchmark benchmark::benchmark_main)
file(GLOB SMA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(smasense-bench ${SMA_BENCH_SOURCES})
target_link_libraries(smasense-bench PRIVATE smacore sma_warnings benchmark::benchmark benchmark::benchmark_main)

# The GUI's memory soak (issue 20): the real main window, accelerated, RSS per recorded hour.
# A plain executable (not Google Benchmark): `QT_QPA_PLATFORM=offscreen build/bench/smasense-soak`.
if(SMA_BUILD_GUI)
  add_executable(smasense-soak soak/soak_main.cpp soak/soak_options.cpp soak/soak_options.h soak/soak_run.cpp
                 soak/soak_run.h)
  sma_include_root(smasense-soak PRIVATE bench)
  target_link_libraries(smasense-soak PRIVATE smagui sma_warnings)
endif()
