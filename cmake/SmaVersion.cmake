# The one version: project(VERSION) into a generated header (build/generated/app_version.h),
# included as "app_version.h" by whatever links sma_version (the binaries, the session library).
configure_file(${PROJECT_SOURCE_DIR}/cmake/app_version.h.in ${CMAKE_BINARY_DIR}/generated/app_version.h @ONLY)
add_library(sma_version INTERFACE)
target_include_directories(sma_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
