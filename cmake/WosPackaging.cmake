# Installation and the Debian package (issue 16): `cmake --install BUILD --prefix P` puts
# P/bin/wos and its data in P/share/wos, where `wos` finds it (wos::dataDirectory: relative to
# its own executable); `cpack -G DEB` in the build folder builds wos_VERSION_ARCH.deb for /usr.
include(GNUInstallDirs)
install(TARGETS wos RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wos)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "wos")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Humanoid motion generation in a world of stairs: footstep planning, IS-MPC, MuJoCo walks")
set(CPACK_PACKAGE_CONTACT "wos developers <wos@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
# The shared libraries' packages (libmujoco, libyaml-cpp, cairo, EGL, ...) found by dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libjs-three")  # three.js, inlined by `wos view`
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "ffmpeg")    # walk.mp4
include(CPack)
