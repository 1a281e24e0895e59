# app: the executables. smasense-cli (headless) and smasense (the GUI).
file(GLOB SMA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(smasense-cli ${SMA_CLI_SOURCES})
target_include_directories(smasense-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smasense-cli PRIVATE smacore)
target_compile_definitions(smasense-cli PRIVATE SMA_APP_VERSION="${PROJECT_VERSION}")

if(SMA_BUILD_GUI)
  file(GLOB SMA_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.h)
  add_executable(smasense ${SMA_GUI_SOURCES})
  target_include_directories(smasense PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(smasense PRIVATE smacore Qt6::Widgets)
  target_compile_definitions(smasense PRIVATE SMA_APP_VERSION="${PROJECT_VERSION}")
endif()
