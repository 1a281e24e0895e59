# The installed program: `cmake --install` into a temporary prefix, the files it must hold, the
# installed binaries run from there (--version, simulate, a rig file found by name), and the
# Debian package `cpack -G DEB` makes (its files and its dependencies against install-deps.sh).
add_test(NAME install.prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh prefix ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work ${PROJECT_VERSION} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.prefix PROPERTIES TIMEOUT 300)
if(SMA_BUILD_GUI)
  add_test(NAME install.deb
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh deb ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/work-deb ${PROJECT_VERSION} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.deb PROPERTIES TIMEOUT 300)
endif()
