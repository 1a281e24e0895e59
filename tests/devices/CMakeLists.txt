# Device tests: protocol, drivers against fake boards and emulators on ptys,
# the firmware in simavr, rig conditioning and safety. Headless, no hardware.
file(GLOB SMA_DEVICE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB SMA_DEVICE_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
# The firmware-in-simavr and soak tests run on their own, one at a time: the
# emulator's pty bridge drops bytes when other tests starve it of CPU.
set(SMA_FIRMWARE_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/simavr_daq_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/simavr_averaging_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/simavr_onboard_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/onboard_bench.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/simavr_standalone_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/simavr_daq_estimator_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/simavr_fastfloat_test.cpp)
list(REMOVE_ITEM SMA_DEVICE_TEST_SOURCES ${SMA_FIRMWARE_TEST_SOURCES})
add_library(smadevices_test_support STATIC ${SMA_DEVICE_TEST_SUPPORT})
target_include_directories(smadevices_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smadevices_test_support PUBLIC smadevices GTest::gtest util PRIVATE sma_warnings)
get_property(sma_fw_elf GLOBAL PROPERTY SMA_FIRMWARE_ELF)
if(TARGET sma_firmware AND TARGET sma_simavr_host)
  target_compile_definitions(smadevices_test_support PUBLIC
    SMA_FIRMWARE_ELF="${sma_fw_elf}" SMA_SIMAVR_HOST="$<TARGET_FILE:sma_simavr_host>")
endif()
if(TARGET sma_scpi_emulator)
  target_compile_definitions(smadevices_test_support PUBLIC SMA_SCPI_EMULATOR="$<TARGET_FILE:sma_scpi_emulator>")
endif()
target_compile_definitions(smadevices_test_support PUBLIC
  SMA_RIG_DIR="${PROJECT_SOURCE_DIR}/resources/rigs")

add_executable(smadevices_tests ${SMA_DEVICE_TEST_SOURCES})
target_link_libraries(smadevices_tests PRIVATE smadevices_test_support sma_warnings)
list(REMOVE_ITEM SMA_FIRMWARE_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/onboard_bench.cpp)
add_executable(smafirmware_tests ${SMA_FIRMWARE_TEST_SOURCES})
# The on-board EKF's figures (issue 22): cycles per step from simavr's counter, RAM, flash, agreement.
add_executable(smaonboard-bench onboard_bench.cpp)
target_link_libraries(smaonboard-bench PRIVATE smadevices_test_support sma_warnings)
target_link_libraries(smafirmware_tests PRIVATE smadevices_test_support sma_warnings)
if(TARGET sma_scpi_emulator)
  add_dependencies(smadevices_tests sma_scpi_emulator)
endif()
# fw_fastfloat.S against avr-libc in simavr's own runner (simavr_fastfloat_test.cpp).
find_program(SMA_SIMAVR_BIN simavr)
get_property(sma_fw_float_check_elf GLOBAL PROPERTY SMA_FW_FLOAT_CHECK_ELF)
if(TARGET sma_fw_float_check AND SMA_SIMAVR_BIN)
  target_compile_definitions(smafirmware_tests PRIVATE SMA_FW_FLOAT_CHECK_ELF="${sma_fw_float_check_elf}"
                             SMA_SIMAVR_BIN="${SMA_SIMAVR_BIN}")
  add_dependencies(smafirmware_tests sma_fw_float_check)
endif()
if(TARGET sma_firmware AND TARGET sma_simavr_host)
  add_dependencies(smafirmware_tests sma_firmware sma_simavr_host)
  add_dependencies(smaonboard-bench sma_firmware sma_simavr_host)
endif()
gtest_discover_tests(smadevices_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 120)
gtest_discover_tests(smafirmware_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 900 RUN_SERIAL TRUE)

# libFuzzer target for the frame parser: only with clang; a bounded run is a test.
find_program(SMA_CLANGXX clang++)
option(SMA_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" ON)
if(SMA_BUILD_FUZZERS AND SMA_CLANGXX)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe.cpp
       "extern \"C\" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n")
  execute_process(COMMAND ${SMA_CLANGXX} -fsanitize=fuzzer ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe.cpp
                          -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe
                  RESULT_VARIABLE sma_fuzz_probe OUTPUT_QUIET ERROR_QUIET)
  if(sma_fuzz_probe EQUAL 0)
    set(fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/frame_parser_fuzz.cpp
        ${PROJECT_SOURCE_DIR}/devices/protocol/frame.cpp
        ${PROJECT_SOURCE_DIR}/devices/protocol/frame_parser.cpp
        ${PROJECT_SOURCE_DIR}/devices/protocol/sequence_tracker.cpp
        ${PROJECT_SOURCE_DIR}/devices/protocol/daq_messages.cpp)
    set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/frame_parser_fuzzer)
    add_custom_command(OUTPUT ${fuzz_bin}
      COMMAND ${SMA_CLANGXX} -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined
              -I${CMAKE_BINARY_DIR}/include/smadevices ${fuzz_sources} -o ${fuzz_bin}
      DEPENDS ${fuzz_sources} COMMENT "clang: frame parser fuzzer" VERBATIM)
    add_custom_target(frame_parser_fuzz ALL DEPENDS ${fuzz_bin})
    add_test(NAME FrameParserFuzz.BoundedRun
             COMMAND ${fuzz_bin} -runs=100000 -max_len=512 -seed=1)
    set_tests_properties(FrameParserFuzz.BoundedRun PROPERTIES TIMEOUT 120)
  else()
    message(STATUS "clang cannot link -fsanitize=fuzzer: frame parser fuzzer not built")
  endif()
endif()

# The on-board EKF's model (devices/firmware/sma_daq/fw_ekf_model.cpp) built for the host in double
# with exact cos/sin: its analytic Jacobian against central differences (issue 22). fw_params.h
# comes from the firmware build.
if(TARGET sma_firmware)
  set(sma_fw_sketch ${PROJECT_SOURCE_DIR}/devices/firmware/sma_daq)
  add_executable(smafw_model_tests fw_host/fw_jacobian_test.cpp ${sma_fw_sketch}/fw_ekf_model.cpp)
  target_include_directories(smafw_model_tests PRIVATE ${sma_fw_sketch} ${CMAKE_BINARY_DIR}/devices/firmware/gen)
  target_compile_definitions(smafw_model_tests PRIVATE FW_REAL=double FW_EXACT_TRIG)
  target_link_libraries(smafw_model_tests PRIVATE sma_warnings GTest::gtest GTest::gtest_main)
  add_dependencies(smafw_model_tests sma_firmware)
  gtest_discover_tests(smafw_model_tests DISCOVERY_TIMEOUT 60)
  # The on-board EKFs (fw_ekf.cpp) in float with the board's polynomials against the host's filters.
  add_executable(smafw_agreement_tests fw_host/fw_agreement_test.cpp ${sma_fw_sketch}/fw_ekf.cpp
                 ${sma_fw_sketch}/fw_ekf_model.cpp)
  target_include_directories(smafw_agreement_tests PRIVATE ${sma_fw_sketch} ${CMAKE_BINARY_DIR}/devices/firmware/gen)
  target_link_libraries(smafw_agreement_tests PRIVATE smacore sma_warnings GTest::gtest GTest::gtest_main)
  add_dependencies(smafw_agreement_tests sma_firmware)
  gtest_discover_tests(smafw_agreement_tests DISCOVERY_TIMEOUT 60)
endif()
