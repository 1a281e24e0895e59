# core: the physics, the estimators and the file formats. Pure C++ + Eigen, never Qt.
file(GLOB_RECURSE SMA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB_RECURSE SMA_RESOURCE_FILES CONFIGURE_DEPENDS
  ${SMA_RESOURCE_DIR}/params/*.json ${SMA_RESOURCE_DIR}/waveforms/*.json
  ${SMA_RESOURCE_DIR}/setpoints/*.json)
set(SMA_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/builtin_resources_data.cpp)
add_custom_command(OUTPUT ${SMA_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DSRC=${SMA_RESOURCE_DIR} -DOUT=${SMA_EMBEDDED}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedResources.cmake
  DEPENDS ${SMA_RESOURCE_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedResources.cmake
  COMMENT "Embedding builtin parameter sets and waveforms")
add_library(smacore STATIC ${SMA_CORE_SOURCES} ${SMA_EMBEDDED})
# Includes are spelled from core/ ("model/sma_model.h"): the include root holds one link
# per core folder.
file(GLOB sma_core_entries RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(sma_core_folders)
foreach(entry ${sma_core_entries})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${entry})
    list(APPEND sma_core_folders ${entry})
  endif()
endforeach()
sma_include_root(smacore PUBLIC BASE ${CMAKE_CURRENT_SOURCE_DIR} ${sma_core_folders})
target_link_libraries(smacore PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json Boost::headers sma_warnings)
set_target_properties(smacore PROPERTIES POSITION_INDEPENDENT_CODE ON)
