# @brief Small helpers so every target gets the same defaults with one call.

# pomeseg_target_defaults(<target>): warnings, include root, C++20.
function(pomeseg_target_defaults target)
  target_compile_options(${target} PRIVATE ${POMESEG_WARNING_FLAGS})
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# pomeseg_engine_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Declares the static library pomeseg_<name> with alias pomeseg::<name> for engine/<name>/.
# Engine modules must never link Qt: this is checked here at configure time and by a test.
function(pomeseg_engine_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target pomeseg_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(pomeseg::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  foreach(dep IN LISTS ARG_PUBLIC_DEPS ARG_PRIVATE_DEPS)
    if(dep MATCHES "^Qt[0-9]*::")
      message(FATAL_ERROR "engine module ${name} must not link Qt (${dep})")
    endif()
  endforeach()
  pomeseg_target_defaults(${target})
endfunction()
