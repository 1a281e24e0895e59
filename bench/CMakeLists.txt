# Google Benchmark executables: speed targets are checked here, never by timed unit tests.
find_package(benchmark REQUIRED)
file(GLOB SMA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(smasense-bench ${SMA_BENCH_SOURCES})
target_link_libraries(smasense-bench PRIVATE smacore benchmark::benchmark benchmark::benchmark_main)

# The GUI's memory soak (issue 20): the real main window, accelerated, RSS per recorded hour.
# A plain executable (not Google Benchmark): `QT_QPA_PLATFORM=offscreen build/bench/smasense-soak`.
if(SMA_BUILD_GUI)
  add_executable(smasense-soak soak/soak_main.cpp soak/soak_options.cpp soak/soak_options.h soak/soak_run.cpp
                 soak/soak_run.h)
  target_include_directories(smasense-soak PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(smasense-soak PRIVATE smagui)
endif()
