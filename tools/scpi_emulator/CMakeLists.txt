# SCPI power-supply emulator on a pty, for the SCPI driver tests (plain C++, openpty).
add_executable(sma_scpi_emulator scpi_emulator.cpp)
target_link_libraries(sma_scpi_emulator PRIVATE util sma_warnings)
