# Helpers every project target uses: the warning set and per-target include roots.

# sma_warnings: the warning flags of our own code. Every project target links it
# (PRIVATE); third-party headers (Eigen, Qt, GoogleTest, Google Benchmark) come in as
# SYSTEM include directories, so the flags judge only our sources. SMA_WERROR (the `ci`
# preset) turns every warning into an error.
# (Our targets are C and C++ only; the AVR firmware is built by custom commands.)
add_library(sma_warnings INTERFACE)
target_compile_options(sma_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(SMA_WERROR)
  target_compile_options(sma_warnings INTERFACE -Werror)
endif()

# sma_include_root(<target> <scope> [SYSTEM] [BASE <dir>] <folder>...): make each <folder>
# (a path under BASE, default the source root; e.g. "devices" or "app/session")
# includable as "<folder>/..." by <target> and, for PUBLIC/INTERFACE, by what links it --
# without putting all of BASE on the include path. The build tree holds, per target, a
# directory with one symbolic link per folder (build/include/smadevices/devices ->
# <source>/devices), and that directory is the target's include root: "devices/rig/rig.h"
# resolves, "app/gui/..." does not. SYSTEM marks the root a system include directory.
function(sma_include_root target scope)
  cmake_parse_arguments(arg "SYSTEM" "BASE;NAME" "" ${ARGN})
  if(NOT arg_BASE)
    set(arg_BASE ${PROJECT_SOURCE_DIR})
  endif()
  if(NOT arg_NAME)
    set(arg_NAME ${target})
  endif()
  set(root ${CMAKE_BINARY_DIR}/include/${arg_NAME})
  foreach(folder ${arg_UNPARSED_ARGUMENTS})
    set(link ${root}/${folder})
    get_filename_component(parent ${link} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    if(NOT IS_SYMLINK ${link})
      file(CREATE_LINK ${arg_BASE}/${folder} ${link} SYMBOLIC)
    endif()
  endforeach()
  if(arg_SYSTEM)
    target_include_directories(${target} SYSTEM ${scope} ${root})
  else()
    target_include_directories(${target} ${scope} ${root})
  endif()
endfunction()

# Imported third-party targets: their include directories become SYSTEM for consumers
# (CMake does this for imported targets unless told otherwise; made explicit here so a
# warning in Eigen or Qt headers never fails the -Werror build).
function(sma_system_includes)
  foreach(t ${ARGN})
    if(TARGET ${t})
      get_target_property(aliased ${t} ALIASED_TARGET)
      if(aliased)
        set(t ${aliased})
      endif()
      set_target_properties(${t} PROPERTIES SYSTEM TRUE)
    endif()
  endforeach()
endfunction()
