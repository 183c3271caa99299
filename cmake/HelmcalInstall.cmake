# What `cmake --install` and `cpack -G DEB` ship. The layout is the one the executable looks for
# relative to itself (src/session/lab_source.cpp): <prefix>/bin/helmcal and <prefix>/share/helmcal.
install(TARGETS helmcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config ${PROJECT_SOURCE_DIR}/procedures
  DESTINATION ${CMAKE_INSTALL_DATADIR}/helmcal)
# The bridge firmware image, where the build has it (gcc-avr installed: hardware/CMakeLists.txt),
# so that a lab can flash its Arduino from the package: docs/bring-up.md.
if(TARGET firmware)
  install(FILES ${CMAKE_BINARY_DIR}/firmware/hmc5883l_bridge.hex DESTINATION ${CMAKE_INSTALL_DATADIR}/helmcal/firmware)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_BINARY_DIR}/src/app/helmcal.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# The Debian package. Its runtime dependencies come from dpkg-shlibdeps (the shared libraries the
# executable links: libmodbus5, libserialport0, libyaml-cpp0.7, libspdlog1.10, libfmt9, ...);
# without dpkg-shlibdeps, the same list for Debian 12 is declared by hand.
set(CPACK_PACKAGE_NAME helmcal)
set(CPACK_PACKAGE_VENDOR "helmcal")
set(CPACK_PACKAGE_CONTACT "helmcal maintainers <helmcal@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Calibrates a satellite magnetometer in a Helmholtz coil system")
set(CPACK_PACKAGE_DESCRIPTION "helmcal drives a Modbus coil supply, an HMC5883L bridge and a \
reference magnetometer through a calibration campaign, fits the paper's inverse model and writes \
a run folder with its report. It includes a simulated lab: \
helmcal run /usr/share/helmcal/procedures/quick-check.yaml --yes")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
find_program(HELMCAL_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(HELMCAL_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6, libstdc++6, libgcc-s1, libmodbus5, libserialport0, libyaml-cpp0.7, libspdlog1.10, libfmt9")
endif()
include(CPack)
