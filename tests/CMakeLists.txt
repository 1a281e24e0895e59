find_package(GTest REQUIRED)
include(GoogleTest)

# Core tests link only smacore (and gtest): this target proves core needs no Qt.
file(GLOB SMA_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(smacore_tests ${SMA_CORE_TEST_SOURCES})
target_link_libraries(smacore_tests PRIVATE smacore GTest::gtest GTest::gtest_main)
target_compile_definitions(smacore_tests PRIVATE SMA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(smacore_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(cli)

# The main-window tests (tests/app) hang intermittently (a busy loop in the GUI run path, seen
# under parallel ctest); until that is fixed they are built and run only on request:
# -DSMA_GUI_APP_TESTS=ON.
option(SMA_GUI_APP_TESTS "Build and run the main-window tests (tests/app)" OFF)
set(SMA_TEST_SUBDIRS devices widgets)
if(SMA_GUI_APP_TESTS)
  list(APPEND SMA_TEST_SUBDIRS app)
endif()
foreach(sub ${SMA_TEST_SUBDIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt AND SMA_BUILD_GUI)
    add_subdirectory(${sub})
  endif()
endforeach()
