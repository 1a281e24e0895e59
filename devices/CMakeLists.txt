# devices: the rig hardware (Arduino DAQ, SCPI supply), the simulated rig and
# replay. Qt Core + SerialPort; the protocol layer is plain C++.
file(GLOB_RECURSE SMA_DEVICES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(FILTER SMA_DEVICES_SOURCES EXCLUDE REGEX "/firmware/")
add_library(smadevices STATIC ${SMA_DEVICES_SOURCES})
# Includes are spelled with the folder ("devices/daq/serial_daq.h") so they cannot
# collide with core's ("sim/..."); the include root holds devices/ only.
sma_include_root(smadevices PUBLIC devices)
target_link_libraries(smadevices PUBLIC smacore Qt6::Core Qt6::SerialPort PRIVATE sma_warnings)
set_target_properties(smadevices PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_subdirectory(firmware)
add_subdirectory(${PROJECT_SOURCE_DIR}/tools/simavr_host ${CMAKE_BINARY_DIR}/tools/simavr_host)
if(EXISTS ${PROJECT_SOURCE_DIR}/tools/scpi_emulator/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tools/scpi_emulator ${CMAKE_BINARY_DIR}/tools/scpi_emulator)
endif()
