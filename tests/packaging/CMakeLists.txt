# @brief The Debian package: built by CPack, unpacked into a temporary root, programs run from there.
find_program(POMESEG_DPKG_DEB dpkg-deb)
if(POMESEG_DPKG_DEB)
  add_test(NAME package_installs_and_runs COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/package_install_test.sh" "${PROJECT_BINARY_DIR}")
  set_tests_properties(package_installs_and_runs PROPERTIES LABELS "build" TIMEOUT 600)
endif()
