find_package(GTest REQUIRED)
include(GoogleTest)
sma_system_includes(GTest::gtest GTest::gtest_main GTest::gmock)

# Core tests link only smacore (and gtest): this target proves core needs no Qt.
file(GLOB SMA_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(smacore_tests ${SMA_CORE_TEST_SOURCES})
target_link_libraries(smacore_tests PRIVATE smacore sma_warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(smacore_tests PRIVATE SMA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(smacore_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(cli)
add_subdirectory(install)

set(SMA_TEST_SUBDIRS devices widgets app)
foreach(sub ${SMA_TEST_SUBDIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt AND SMA_BUILD_GUI)
    add_subdirectory(${sub})
  endif()
endforeach()
