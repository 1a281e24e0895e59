# Test host that runs the DAQ firmware ELF in simavr (Debian: simavr, libsimavr-dev).
find_path(SMA_SIMAVR_INCLUDE sim_avr.h PATH_SUFFIXES simavr)
find_path(SMA_SIMAVR_PARTS_INCLUDE uart_pty.h PATH_SUFFIXES simavr/parts)
find_library(SMA_SIMAVR_LIB simavr)
find_library(SMA_SIMAVR_PARTS_LIB NAMES simavrparts)
if(NOT (SMA_SIMAVR_INCLUDE AND SMA_SIMAVR_PARTS_INCLUDE AND SMA_SIMAVR_LIB AND SMA_SIMAVR_PARTS_LIB))
  message(STATUS "simavr not found (apt-get install simavr libsimavr-dev): firmware-in-the-loop tests will skip")
  return()
endif()
add_executable(sma_simavr_host simavr_host.c)
target_include_directories(sma_simavr_host SYSTEM PRIVATE ${SMA_SIMAVR_INCLUDE} ${SMA_SIMAVR_PARTS_INCLUDE})
# Shared libsimavrparts: the static one drags in OpenGL for its display parts.
target_link_libraries(sma_simavr_host PRIVATE ${SMA_SIMAVR_PARTS_LIB} ${SMA_SIMAVR_LIB} pthread util sma_warnings)
target_compile_options(sma_simavr_host PRIVATE -Wno-pedantic)
