# @brief libFuzzer targets, built with clang (the main build may use GCC) when clang++ is installed.
find_program(POMESEG_CLANGXX NAMES clang++-14 clang++ DOC "clang++ for the libFuzzer targets")
if(NOT POMESEG_CLANGXX)
  message(STATUS "pomeseg: clang++ not found; the libFuzzer targets are not built")
  return()
endif()

# pomeseg_add_fuzzer(NAME SOURCES <engine sources> [CXX17_SOURCES <engine sources>] [FLAGS <compile flags>]
#                    [LINK <link flags>] CORPUS <dir> RUNS <n> [MAX_LEN <bytes>]):
# bin/NAME from NAME.cpp and the given engine sources, compiled with clang (libFuzzer, ASan, UBSan: the engine's
# code is instrumented, the libraries it calls are not), and a short deterministic run in the suite (ctest -L fuzz)
# from the committed seeds in corpus/CORPUS; new inputs go to the build tree, the seeds stay as they are.
# CXX17_SOURCES are compiled apart as C++17 (the ROS-facing sources: ROS 1's generated messages are not C++20).
# Every engine header, a dependency of every fuzzer: the binaries are built by one clang command each, without a
# depfile, so without this a changed header (a default, a struct) left the fuzzers testing the code before it.
file(GLOB_RECURSE POMESEG_FUZZ_ENGINE_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/engine/*.h")
function(pomeseg_add_fuzzer name)
  cmake_parse_arguments(PARSE_ARGV 1 FUZZ "" "CORPUS;RUNS;MAX_LEN" "SOURCES;CXX17_SOURCES;FLAGS;LINK;DEPENDS")
  if(NOT FUZZ_MAX_LEN)
    set(FUZZ_MAX_LEN 4096)
  endif()
  set(binary "${PROJECT_BINARY_DIR}/bin/${name}")
  set(sources "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp")
  foreach(source IN LISTS FUZZ_SOURCES)
    list(APPEND sources "${PROJECT_SOURCE_DIR}/${source}")
  endforeach()
  set(sanitize -O1 -g -fno-sanitize-recover=undefined -I "${PROJECT_SOURCE_DIR}" -I "${EIGEN3_INCLUDE_DIR}")
  set(objects "")
  foreach(source IN LISTS FUZZ_CXX17_SOURCES)
    get_filename_component(stem "${source}" NAME_WE)
    set(object "${CMAKE_CURRENT_BINARY_DIR}/${name}-objects/${stem}.o")
    add_custom_command(OUTPUT "${object}"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/${name}-objects"
      COMMAND "${POMESEG_CLANGXX}" -std=c++17 -Wno-deprecated-declarations -fsanitize=fuzzer-no-link,address,undefined
              ${sanitize} ${FUZZ_FLAGS} -c "${PROJECT_SOURCE_DIR}/${source}" -o "${object}"
      DEPENDS "${PROJECT_SOURCE_DIR}/${source}" ${FUZZ_DEPENDS} ${POMESEG_FUZZ_ENGINE_HEADERS}
      COMMENT "Compiling ${source} (C++17) for ${name}"
      VERBATIM)
    list(APPEND objects "${object}")
  endforeach()
  add_custom_command(OUTPUT "${binary}"
    COMMAND "${POMESEG_CLANGXX}" -std=c++20 -fsanitize=fuzzer,address,undefined ${sanitize} ${FUZZ_FLAGS} ${sources}
            ${objects} ${FUZZ_LINK} -o "${binary}"
    DEPENDS ${sources} ${objects} ${FUZZ_DEPENDS} ${POMESEG_FUZZ_ENGINE_HEADERS} "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_checks.h"
    COMMENT "Building ${name} with clang (libFuzzer, ASan, UBSan)"
    VERBATIM)
  add_custom_target(${name} ALL DEPENDS "${binary}")
  set(corpus "${PROJECT_BINARY_DIR}/fuzz-corpus/${FUZZ_CORPUS}")
  string(REGEX REPLACE "_fuzzer$" "" test "fuzz_${name}")
  add_test(NAME ${test}
    COMMAND sh -c "mkdir -p '${corpus}' && exec '${binary}' -seed=1 -runs=${FUZZ_RUNS} -max_len=${FUZZ_MAX_LEN} -timeout=10 '${corpus}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${FUZZ_CORPUS}'")
  set_tests_properties(${test} PROPERTIES LABELS "fuzz" TIMEOUT 300)
endfunction()

# pomeseg-armd's request parser.
pomeseg_add_fuzzer(armd_request_fuzzer CORPUS armd RUNS 40000
  SOURCES engine/devices/armd_protocol.cpp engine/devices/tcp_socket.cpp engine/planning/planner_names.cpp
          engine/core/error.cpp)

# Batch manifests (CSV, JSON) and the CSV config cell.
pomeseg_add_fuzzer(batch_manifest_fuzzer CORPUS batch-manifest RUNS 20000
  SOURCES engine/batch/manifest.cpp engine/io/json_file.cpp engine/io/atomic_file.cpp engine/core/host_name.cpp
          engine/core/error.cpp
  DEPENDS "${PROJECT_SOURCE_DIR}/engine/batch/manifest.h")

# Point clouds (PCD ascii / binary / binary_compressed, PLY ascii / binary LE / BE) through pomeseg's checks and
# PCL's readers, labelled clouds, SemanticKITTI .label / .bin, class tables.
find_library(POMESEG_PCL_IO pcl_io REQUIRED)
find_library(POMESEG_PCL_IO_PLY pcl_io_ply REQUIRED)
find_library(POMESEG_PCL_COMMON pcl_common REQUIRED)
set(pcl_include_flags "${PCL_INCLUDE_DIRS}")
list(TRANSFORM pcl_include_flags PREPEND "-I")
pomeseg_add_fuzzer(cloud_file_fuzzer CORPUS cloud-file RUNS 1500
  SOURCES engine/io/cloud_reader.cpp engine/io/cloud_writer.cpp engine/io/ascii_body_check.cpp engine/io/pcd_header.cpp
          engine/io/ply_header.cpp engine/io/header_text.cpp engine/io/pcl_cloud_conversion.cpp
          engine/io/pcl_silence.cpp engine/io/cloud_file_info.cpp engine/io/label_files.cpp engine/io/atomic_file.cpp
          engine/core/host_name.cpp engine/core/memory_ceiling.cpp
          engine/io/json_file.cpp engine/core/point_cloud.cpp engine/core/point_labels.cpp engine/core/error.cpp
  FLAGS ${pcl_include_flags}
  LINK "${POMESEG_PCL_IO}" "${POMESEG_PCL_IO_PLY}" "${POMESEG_PCL_COMMON}")

# Scene files, intrinsics.json, workcell and camera mount files, poses.txt lines.
pomeseg_add_fuzzer(config_file_fuzzer CORPUS config-file RUNS 20000
  SOURCES engine/sim/scene_spec.cpp engine/session/session.cpp engine/planning/workcell.cpp
          engine/planning/planning_scene.cpp engine/robot/mount_file.cpp engine/robot/kinematics.cpp
          engine/robot/sawyer.cpp engine/core/pose.cpp engine/core/error.cpp engine/core/intrinsics.cpp
          engine/core/camera_profile.cpp engine/io/json_file.cpp engine/io/atomic_file.cpp engine/core/host_name.cpp)

# Session folders (session.json, poses.txt, scene_gt.json, a frame's PNGs) and label projects (JSON, cloud,
# suggestions). Seeds: POMESEG_FUZZ_WRITE_SEEDS=tests/fuzz/corpus/folder build/bin/folder_fuzzer
find_library(POMESEG_OPENCV_CORE opencv_core REQUIRED)
find_library(POMESEG_OPENCV_IMGPROC opencv_imgproc REQUIRED)
find_library(POMESEG_OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)
pomeseg_add_fuzzer(folder_fuzzer CORPUS folder RUNS 1500
  SOURCES engine/session/session_reader.cpp engine/session/session_writer.cpp engine/session/session.cpp
          engine/annotation/label_project.cpp engine/io/image_io.cpp engine/io/folder_confinement.cpp
          engine/io/cloud_reader.cpp engine/io/cloud_writer.cpp engine/io/ascii_body_check.cpp engine/io/pcd_header.cpp
          engine/io/ply_header.cpp engine/io/header_text.cpp engine/io/pcl_cloud_conversion.cpp
          engine/io/pcl_silence.cpp engine/io/cloud_file_info.cpp engine/io/label_files.cpp engine/io/atomic_file.cpp
          engine/io/json_file.cpp engine/core/host_name.cpp engine/core/memory_ceiling.cpp engine/core/point_cloud.cpp
          engine/core/point_labels.cpp engine/core/error.cpp engine/core/intrinsics.cpp engine/core/camera_profile.cpp
          engine/core/pose.cpp
  FLAGS ${pcl_include_flags} -I/usr/include/opencv4
  LINK "${POMESEG_PCL_IO}" "${POMESEG_PCL_IO_PLY}" "${POMESEG_PCL_COMMON}" "${POMESEG_OPENCV_CORE}"
       "${POMESEG_OPENCV_IMGPROC}" "${POMESEG_OPENCV_IMGCODECS}")

# Run configurations (--config, a batch's --config and config cells, the GUI's pipeline settings): perception,
# segmentation and camera sections, written back and read again, with a command line's sampler overrides.
# Seeds: POMESEG_FUZZ_WRITE_SEEDS=tests/fuzz/corpus/run-config build/bin/run_config_fuzzer
find_library(POMESEG_OPENCV_ML opencv_ml REQUIRED)
pomeseg_add_fuzzer(run_config_fuzzer CORPUS run-config RUNS 20000
  SOURCES engine/scan/run_config.cpp engine/scan/camera_defaults.cpp engine/perception/pipeline_config.cpp
          engine/perception/color_filter.cpp engine/perception/learned_color_model.cpp
          engine/segmentation/segmentation_config.cpp engine/io/json_file.cpp engine/io/atomic_file.cpp
          engine/core/host_name.cpp engine/core/error.cpp engine/core/camera_profile.cpp engine/core/intrinsics.cpp
          engine/core/utc_time.cpp engine/core/progress.cpp
  FLAGS -I/usr/include/opencv4
  LINK "${POMESEG_OPENCV_CORE}" "${POMESEG_OPENCV_IMGPROC}" "${POMESEG_OPENCV_ML}")

# RealSense .bag files (pomeseg's own bag reader and roscpp's deserialisation), imported into a session and read
# back. Seeds: tests/fuzz/make_bag_seeds.py tests/fuzz/corpus/bag
if(POMESEG_ROS_ENABLED)
  find_library(POMESEG_ROSCPP_SERIALIZATION roscpp_serialization REQUIRED)
  find_library(POMESEG_ROSTIME rostime REQUIRED)
  find_library(POMESEG_CPP_COMMON cpp_common REQUIRED)
  find_library(POMESEG_FUZZ_ROSLZ4 roslz4 REQUIRED)
  find_library(POMESEG_FUZZ_BZ2 bz2 REQUIRED)
  pomeseg_add_fuzzer(bag_fuzzer CORPUS bag RUNS 1500 MAX_LEN 8192
    SOURCES engine/rosbridge/realsense_bag.cpp engine/rosbridge/image_messages.cpp engine/session/session_writer.cpp
            engine/session/session_reader.cpp engine/session/session.cpp engine/io/image_io.cpp
            engine/io/folder_confinement.cpp engine/io/atomic_file.cpp engine/io/json_file.cpp
            engine/robot/kinematics.cpp engine/robot/sawyer.cpp engine/core/host_name.cpp
            engine/core/memory_ceiling.cpp engine/core/error.cpp engine/core/intrinsics.cpp
            engine/core/camera_profile.cpp engine/core/pose.cpp
    CXX17_SOURCES engine/rosbridge/ros_bag.cpp engine/rosbridge/ros_messages.cpp engine/rosbridge/ros_plain_values.cpp
    FLAGS -I/usr/include/opencv4
    LINK "${POMESEG_ROSCPP_SERIALIZATION}" "${POMESEG_ROSTIME}" "${POMESEG_CPP_COMMON}" "${POMESEG_FUZZ_ROSLZ4}"
         "${POMESEG_FUZZ_BZ2}" "${POMESEG_OPENCV_CORE}" "${POMESEG_OPENCV_IMGPROC}" "${POMESEG_OPENCV_IMGCODECS}")
endif()
