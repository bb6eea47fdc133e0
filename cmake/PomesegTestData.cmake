# @brief Configure-time check that the real sensor data the tests read (tests/data) is present and intact.

# pomeseg_check_test_data(<dir>): every file listed in <dir>/SHA256SUMS must exist with that hash; the first that
# does not stops the configuration with one line naming it (rather than dozens of failing tests later).
function(pomeseg_check_test_data dir)
  set(manifest "${dir}/SHA256SUMS")
  if(NOT EXISTS "${manifest}")
    message(FATAL_ERROR "pomeseg: test data manifest missing: ${manifest} (a partial checkout? "
                        "or configure with -DPOMESEG_BUILD_TESTS=OFF)")
  endif()
  file(STRINGS "${manifest}" lines)
  set(count 0)
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "^([0-9a-f]+)  (.+)$")
      message(FATAL_ERROR "pomeseg: ${manifest}: malformed line '${line}' (expected '<sha256>  <path>')")
    endif()
    set(expected "${CMAKE_MATCH_1}")
    set(file "${dir}/${CMAKE_MATCH_2}")
    if(NOT EXISTS "${file}")
      message(FATAL_ERROR "pomeseg: test data missing: ${file} (see tests/data/README.md; "
                          "or configure with -DPOMESEG_BUILD_TESTS=OFF)")
    endif()
    file(SHA256 "${file}" actual)
    if(NOT actual STREQUAL expected)
      message(FATAL_ERROR "pomeseg: test data damaged: ${file} (SHA-256 ${actual}, expected ${expected}; "
                          "a Git LFS pointer or a line-ending conversion?)")
    endif()
    math(EXPR count "${count} + 1")
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${manifest}")
  message(STATUS "pomeseg: ${count} test data files present (tests/data)")
endfunction()
