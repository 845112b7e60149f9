# Installation layout and the Debian package (cpack -G DEB); README "Installing".
#   bin/tumblerig                                 the program (app/CMakeLists.txt installs it)
#   share/tumblerig/schemas/*.schema.json         recipe, rig config, report and per-DUT record formats
#   share/tumblerig/examples/{recipes,rigs}/      the fixtures, to start a station's own files from
#   lib/udev/rules.d/60-tumblerig.rules           /dev/gpiochip* to group gpio, /dev/i2c-* to i2c
# The program reads none of these at run time (recipes and rig configs are given on the command
# line; the simulated rig is built in), so an installed binary depends on no source tree.
include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/schemas/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tumblerig/schemas
        FILES_MATCHING PATTERN "*.schema.json")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/fixtures/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tumblerig/examples
        FILES_MATCHING PATTERN "*.json")
# The fixtures' "$schema" (an editor's hint; the program does not read it) points into the source
# tree, ../../config/schemas/; installed, the schemas are at ../../schemas/ from an example.
install(CODE "set(tr_examples \"${CMAKE_INSTALL_DATADIR}/tumblerig/examples\")")
install(CODE [[
  file(GLOB_RECURSE examples "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/${tr_examples}/*.json")
  foreach(f IN LISTS examples)
    file(READ "${f}" text)
    string(REPLACE "\"../../config/schemas/" "\"../../schemas/" text "${text}")
    file(WRITE "${f}" "${text}")
  endforeach()
]])
# Debian 12's udev (252) reads /usr/lib/udev/rules.d (the package's) and /usr/local/lib/udev/rules.d
# (a `cmake --install` to /usr/local), so the prefix-relative path serves both.
install(FILES 60-tumblerig.rules DESTINATION lib/udev/rules.d)

# cpack builds the package from what `make install` would install, and would first build every
# target (the test suite too) unless told that the install step needs only what it installs.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON PARENT_SCOPE)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tumblerig)
set(CPACK_PACKAGE_VENDOR tumblerig)
set(CPACK_PACKAGE_CONTACT "tumblerig maintainers <tumblerig@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "end-of-line screening of MEMS accelerometers on a stepper turntable")
set(CPACK_PACKAGE_DESCRIPTION "tumblerig turns a fixture of MPU-9250 / LSM9DS1 accelerometers through a scripted
angle schedule on a STEP/DIR stepper turntable (libgpiod, i2c-dev) and writes a
JSON pass/fail diagnostic per device from the statistics of the gravity modulus.
A built-in simulated rig runs the same code without hardware.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)  # RelWithDebInfo's debug info would make up most of the .deb
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # tumblerig_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION electronics)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Library dependencies come from dpkg-shlibdeps (dpkg-dev) on the built binary, so they name the
# versions this build really links against (libgpiodcxx1, libspdlog1.10, libstdc++6, ...);
# passwd for postinst's groupadd.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS passwd)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS udev)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/postinst)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)

# The package test needs root (chroot, mounts), Debian's mirror and a minute; it is not part of
# scripts/test.sh (which CI runs inside a chroot already), only of a build configured with
# -DTUMBLERIG_PACKAGE_TEST=ON: ctest -L package. tests/package/install-test.sh says what it checks.
option(TUMBLERIG_PACKAGE_TEST "Register the .deb install test (ctest -L package; root)" OFF)
if(TUMBLERIG_PACKAGE_TEST)
  add_test(NAME package_install
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/package/install-test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(package_install PROPERTIES LABELS package TIMEOUT 900)
endif()
