# App tests: the session controller, `smasense-cli run`, offline analysis and the main
# window, on the simulated rig, offscreen.
file(GLOB SMA_APP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smaapp_tests ${SMA_APP_TEST_SOURCES})
target_link_libraries(smaapp_tests PRIVATE smagui sma_warnings Qt6::Test GTest::gtest CLI11::CLI11)
# smasense-cli's option parser, unit-tested here (the CLI itself is an executable): "cli/arg_parser.h".
target_sources(smaapp_tests PRIVATE ${PROJECT_SOURCE_DIR}/app/cli/arg_parser.cpp)
sma_include_root(smaapp_tests PRIVATE BASE ${PROJECT_SOURCE_DIR}/app NAME smaapp_tests-cli cli)
target_compile_definitions(smaapp_tests PRIVATE SMA_CLI_PATH="$<TARGET_FILE:smasense-cli>" SMA_GUI_PATH="$<TARGET_FILE:smasense>" SMA_RESOURCE_DIR="${SMA_RESOURCE_DIR}")
add_dependencies(smaapp_tests smasense-cli smasense)
gtest_discover_tests(smaapp_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 240)
