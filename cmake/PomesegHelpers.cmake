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
  pomeseg_register_module(${target} engine)
endfunction()

# pomeseg_register_module(<target> <layer>): records a library of the project's own in the module graph that
# tests/build/check_module_layering.py checks (layer: engine or widgets).
function(pomeseg_register_module target layer)
  set_property(GLOBAL APPEND PROPERTY POMESEG_MODULE_TARGETS "${target}")
  set_property(TARGET ${target} PROPERTY POMESEG_LAYER "${layer}")
endfunction()

# pomeseg_write_module_graph(<file>): once every target exists, writes one line per registered module:
# "<layer> <module> <source folder>: <the modules it links, directly> | <its .cpp files, relative to the folder>"
# (module = the target without "pomeseg_").
function(pomeseg_write_module_graph file)
  get_property(targets GLOBAL PROPERTY POMESEG_MODULE_TARGETS)
  set(lines "")
  foreach(target IN LISTS targets)
    get_target_property(links ${target} LINK_LIBRARIES)
    get_target_property(layer ${target} POMESEG_LAYER)
    get_target_property(folder ${target} SOURCE_DIR)
    get_target_property(sources ${target} SOURCES)
    set(cpp_files "")
    foreach(source IN LISTS sources)
      if(source MATCHES "\\.cpp$" AND NOT IS_ABSOLUTE "${source}")
        list(APPEND cpp_files "${source}")
      endif()
    endforeach()
    list(JOIN cpp_files " " cpp_files)
    file(RELATIVE_PATH folder "${PROJECT_SOURCE_DIR}" "${folder}")
    set(deps "")
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")  # a link-only dependency is one too
      if(TARGET ${link})
        get_target_property(aliased ${link} ALIASED_TARGET)
        if(aliased)
          set(link ${aliased})
        endif()
        if(link IN_LIST targets)
          string(REGEX REPLACE "^pomeseg_" "" link "${link}")
          list(APPEND deps ${link})
        endif()
      endif()
    endforeach()
    string(REGEX REPLACE "^pomeseg_" "" module "${target}")
    list(JOIN deps " " deps)
    string(APPEND lines "${layer} ${module} ${folder}: ${deps} | ${cpp_files}\n")
  endforeach()
  file(WRITE "${file}" "${lines}")
endfunction()
