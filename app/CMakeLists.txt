# app: the executables. smasense-cli (headless) and smasense (the GUI), and the session
# library both use to run live experiments (built with the Qt parts, SMA_BUILD_GUI).
file(GLOB SMA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(NOT SMA_BUILD_GUI)
  # `run` drives the devices, which need Qt.
  list(REMOVE_ITEM SMA_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_command.cpp)
  list(REMOVE_ITEM SMA_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/evaluate_command.cpp)
endif()
add_executable(smasense-cli ${SMA_CLI_SOURCES})
target_include_directories(smasense-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smasense-cli PRIVATE smacore CLI11::CLI11 sma_warnings)
target_link_libraries(smasense-cli PRIVATE sma_version)

if(SMA_BUILD_GUI)
  # The session controller and the filter worker: one run, shared by the GUI and `smasense-cli run`.
  file(GLOB SMA_SESSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/session/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/session/*.h)
  add_library(smasession STATIC ${SMA_SESSION_SOURCES})
  sma_include_root(smasession PUBLIC app/session)
  target_link_libraries(smasession PUBLIC smacore smadevices Qt6::Core PRIVATE sma_warnings)
  target_link_libraries(smasession PRIVATE sma_version)
  # Rig files by name (rig_files.h): the installed data folder relative to the binary, else the source tree's.
  file(RELATIVE_PATH sma_data_from_bindir ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
       ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/smasense)
  target_compile_definitions(smasession PRIVATE SMA_DATA_FROM_BINDIR="${sma_data_from_bindir}"
                             SMA_SOURCE_RESOURCE_DIR="${SMA_RESOURCE_DIR}")

  target_link_libraries(smasense-cli PRIVATE smasession)
  target_compile_definitions(smasense-cli PRIVATE SMA_HAVE_SESSION=1)

  # The GUI: everything but main() in a library, so the tests can build the main window.
  file(GLOB SMA_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.h
       ${CMAKE_CURRENT_SOURCE_DIR}/gui/calibration/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gui/calibration/*.h)
  list(REMOVE_ITEM SMA_GUI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/gui/main.cpp)
  add_library(smagui STATIC ${SMA_GUI_SOURCES})
  sma_include_root(smagui PUBLIC app/gui)
  target_link_libraries(smagui PUBLIC smasession smawidgets Qt6::Widgets Qt6::SerialPort PRIVATE sma_warnings)
  target_link_libraries(smagui PRIVATE sma_version)

  add_executable(smasense ${CMAKE_CURRENT_SOURCE_DIR}/gui/main.cpp)
  target_link_libraries(smasense PRIVATE smagui sma_warnings)
  target_link_libraries(smasense PRIVATE sma_version)
endif()
