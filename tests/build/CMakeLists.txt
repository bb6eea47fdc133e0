# Build hygiene: nothing links Qt5 (Debian's PCL/VTK/OpenCV can drag it in); the engine is Qt-free.
add_test(NAME build_no_qt5_linkage
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_linkage.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
add_test(NAME build_no_qt5_linkage_self_test COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_linkage.sh" --self-test)
set_tests_properties(build_no_qt5_linkage build_no_qt5_linkage_self_test PROPERTIES LABELS build)
# The ROS parts are optional: a configuration without them builds the programs with no ROS at all.
add_test(NAME build_without_ros COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_without_ros.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(build_without_ros PROPERTIES LABELS build TIMEOUT 300)
# The repository stands alone: nothing in it names the folder beside a developer's checkout.
add_test(NAME build_stands_alone COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_stands_alone.sh" "${PROJECT_SOURCE_DIR}")
add_test(NAME build_stands_alone_self_test COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_stands_alone.sh" --self-test)
set_tests_properties(build_stands_alone build_stands_alone_self_test PROPERTIES LABELS build)
# Arrows that point one way: the real-robot path never depends on the simulator; includes follow the link graph.
find_program(POMESEG_PYTHON3 python3 REQUIRED)
add_test(NAME build_module_layering
  COMMAND ${POMESEG_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/check_module_layering.py" "${PROJECT_BINARY_DIR}/module_graph.txt"
          "${PROJECT_SOURCE_DIR}")
add_test(NAME build_module_layering_self_test
  COMMAND ${POMESEG_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/check_module_layering.py" --self-test)
set_tests_properties(build_module_layering build_module_layering_self_test PROPERTIES LABELS build)
# The code style is .clang-format's (clang-format 14).
add_test(NAME build_format COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh" "${PROJECT_SOURCE_DIR}")
add_test(NAME build_format_self_test COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh" --self-test)
set_tests_properties(build_format build_format_self_test PROPERTIES LABELS build)
# Missing or damaged test data stops the configuration with one line naming the file.
add_test(NAME build_test_data_check COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_test_data.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(build_test_data_check PROPERTIES LABELS build)
