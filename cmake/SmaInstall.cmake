# `cmake --install` (GNUInstallDirs) and the Debian package (`cpack -G DEB`).
#   bin/smasense, bin/smasense-cli
#   share/smasense/{params,waveforms,rigs}/*.json   the builtin sets and waveforms (also compiled in)
#                                                  and the rig files, found by name (app/session/rig_files.h)
#   share/applications/smasense.desktop, share/icons/hicolor/{scalable,NxN}/apps/smasense.{svg,png},
#   share/metainfo/<id>.metainfo.xml (AppStream), share/doc/smasense/ (README, docs)
# tests/install checks the installed tree and the package (tests/install/CMakeLists.txt).
set(SMA_DATA_DIR ${CMAKE_INSTALL_DATADIR}/smasense)
set(SMA_APPSTREAM_ID io.github.sma_selfsense.smasense)
set(SMA_RELEASE_DATE 2026-12-23)  # of project(VERSION): change both together
set(SMA_ICON_SIZES 16 24 32 48 64 128 256)

install(TARGETS smasense-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${SMA_RESOURCE_DIR}/params ${SMA_RESOURCE_DIR}/waveforms ${SMA_RESOURCE_DIR}/rigs
        DESTINATION ${SMA_DATA_DIR} FILES_MATCHING PATTERN "*.json")
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/smasense)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/smasense/docs
        FILES_MATCHING PATTERN "*.md")

if(SMA_BUILD_GUI)
  install(TARGETS smasense RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(desktop ${SMA_RESOURCE_DIR}/desktop)
  install(FILES ${desktop}/smasense.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${desktop}/smasense.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  configure_file(${desktop}/smasense.metainfo.xml ${CMAKE_BINARY_DIR}/generated/${SMA_APPSTREAM_ID}.metainfo.xml @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/generated/${SMA_APPSTREAM_ID}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)

  # The PNG sizes are drawn from the SVG at build time (tools/icon_render).
  add_subdirectory(${PROJECT_SOURCE_DIR}/tools/icon_render ${CMAKE_BINARY_DIR}/tools/icon_render)
  set(icon_dir ${CMAKE_BINARY_DIR}/icons)
  set(icon_pngs)
  foreach(s ${SMA_ICON_SIZES})
    list(APPEND icon_pngs ${icon_dir}/${s}x${s}/smasense.png)
    install(FILES ${icon_dir}/${s}x${s}/smasense.png DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${s}x${s}/apps)
  endforeach()
  add_custom_command(OUTPUT ${icon_pngs}
    COMMAND icon_render ${desktop}/smasense.svg ${icon_dir} ${SMA_ICON_SIZES}
    DEPENDS icon_render ${desktop}/smasense.svg
    COMMENT "Drawing the icon's PNG sizes")
  add_custom_target(sma_icons ALL DEPENDS ${icon_pngs})
endif()

# The package's dependencies are the run-time halves of what scripts/install-deps.sh installs to
# build (tests/install checks both ways: every library the installed binaries load belongs to one
# of these, and each of these comes from the same Debian source as a package install-deps.sh names,
# or is the compiler's run time). Debian 12 names.
set(SMA_DEB_DEPENDS libc6 libstdc++6 libgcc-s1)
if(SMA_BUILD_GUI)
  # qt6-qpa-plugins: the xcb/wayland platform plugins the GUI loads at run time (not linked).
  list(APPEND SMA_DEB_DEPENDS libqt6core6 libqt6gui6 libqt6widgets6 libqt6charts6 libqt6serialport6 libqt6svg6
       qt6-qpa-plugins)
endif()
list(JOIN SMA_DEB_DEPENDS ", " sma_deb_depends)

set(CPACK_PACKAGE_NAME smasense)
set(CPACK_PACKAGE_VENDOR "SMA SelfSense")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Self-sensing of shape memory alloy wire actuators from their resistance")
set(CPACK_PACKAGE_DESCRIPTION "A Kalman filter fed the applied voltage and the measured resistance estimates an SMA wire's temperature and stress and from them its displacement: a GUI (smasense) and a command line (smasense-cli).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "SMA SelfSense developers <smasense@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${sma_deb_depends}")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
