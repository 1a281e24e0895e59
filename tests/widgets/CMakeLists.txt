# Widget tests: GoogleTest with a QApplication on the offscreen platform.
file(GLOB SMA_WIDGET_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smawidgets_tests ${SMA_WIDGET_TEST_SOURCES})
target_link_libraries(smawidgets_tests PRIVATE smawidgets sma_warnings GTest::gtest)
gtest_discover_tests(smawidgets_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
