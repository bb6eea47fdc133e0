# @brief libFuzzer targets, built with clang (the main build may use GCC) when clang++ is installed.
find_program(POMESEG_CLANGXX NAMES clang++-14 clang++ DOC "clang++ for the libFuzzer targets")
if(NOT POMESEG_CLANGXX)
  message(STATUS "pomeseg: clang++ not found; the libFuzzer targets are not built")
  return()
endif()
set(fuzzer "${PROJECT_BINARY_DIR}/bin/armd_request_fuzzer")
set(sources
  "${CMAKE_CURRENT_SOURCE_DIR}/armd_request_fuzzer.cpp"
  "${PROJECT_SOURCE_DIR}/engine/devices/armd_protocol.cpp"
  "${PROJECT_SOURCE_DIR}/engine/devices/tcp_socket.cpp"
  "${PROJECT_SOURCE_DIR}/engine/planning/planner_names.cpp"
  "${PROJECT_SOURCE_DIR}/engine/core/error.cpp")
add_custom_command(OUTPUT "${fuzzer}"
  COMMAND "${POMESEG_CLANGXX}" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -I "${PROJECT_SOURCE_DIR}" -I "${EIGEN3_INCLUDE_DIR}" ${sources} -o "${fuzzer}"
  DEPENDS ${sources}
  COMMENT "Building the armd request fuzzer with clang (libFuzzer, ASan, UBSan)"
  VERBATIM)
add_custom_target(armd_request_fuzzer ALL DEPENDS "${fuzzer}")
# A short deterministic run in the suite; new inputs go to the build tree, the seeds stay as they are.
add_test(NAME fuzz_armd_request
  COMMAND sh -c "mkdir -p '${PROJECT_BINARY_DIR}/fuzz-corpus/armd' && exec '${fuzzer}' -seed=1 -runs=40000 -max_len=4096 -timeout=10 '${PROJECT_BINARY_DIR}/fuzz-corpus/armd' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/armd'")
set_tests_properties(fuzz_armd_request PROPERTIES LABELS "fuzz" TIMEOUT 300)

# Batch manifests (CSV, JSON) and the CSV config cell.
set(manifest_fuzzer "${PROJECT_BINARY_DIR}/bin/batch_manifest_fuzzer")
set(manifest_sources
  "${CMAKE_CURRENT_SOURCE_DIR}/batch_manifest_fuzzer.cpp"
  "${PROJECT_SOURCE_DIR}/engine/batch/manifest.cpp"
  "${PROJECT_SOURCE_DIR}/engine/io/json_file.cpp"
  "${PROJECT_SOURCE_DIR}/engine/io/atomic_file.cpp"
  "${PROJECT_SOURCE_DIR}/engine/core/error.cpp")
add_custom_command(OUTPUT "${manifest_fuzzer}"
  COMMAND "${POMESEG_CLANGXX}" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -I "${PROJECT_SOURCE_DIR}" ${manifest_sources} -o "${manifest_fuzzer}"
  DEPENDS ${manifest_sources} "${PROJECT_SOURCE_DIR}/engine/batch/manifest.h"
  COMMENT "Building the batch manifest fuzzer with clang (libFuzzer, ASan, UBSan)"
  VERBATIM)
add_custom_target(batch_manifest_fuzzer ALL DEPENDS "${manifest_fuzzer}")
add_test(NAME fuzz_batch_manifest
  COMMAND sh -c "mkdir -p '${PROJECT_BINARY_DIR}/fuzz-corpus/batch-manifest' && exec '${manifest_fuzzer}' -seed=1 -runs=20000 -max_len=4096 -timeout=10 '${PROJECT_BINARY_DIR}/fuzz-corpus/batch-manifest' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/batch-manifest'")
set_tests_properties(fuzz_batch_manifest PROPERTIES LABELS "fuzz" TIMEOUT 300)
