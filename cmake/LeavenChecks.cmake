# Compiler checks for the project's own code: warnings and sanitizers.
#
# LEAVEN_WARNINGS (ON): -Wall -Wextra on the project's own sources. Targets
#   made of generated code (the VTK Python and client-server wrappers, the
#   plugin's registration code) are left alone, and third-party headers are
#   included as system headers (imported targets), so only the project's code
#   is checked. LEAVEN_WARNINGS_AS_ERRORS (OFF) adds -Werror, for CI.
# LEAVEN_SANITIZE (empty): a -fsanitize= list for everything built here, e.g.
#   "address,undefined" or "thread". Frame pointers are kept, so the reports'
#   stacks are complete; UBSan stops at the first finding. The suppression files
#   for the tests' runs are in Testing/Sanitizers.

option(LEAVEN_WARNINGS "Compile the project's own code with -Wall -Wextra" ON)
option(LEAVEN_WARNINGS_AS_ERRORS "Make the project's warnings errors (-Werror)" OFF)
set(LEAVEN_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...): e.g. address,undefined or thread")

set(LEAVEN_WARNING_FLAGS)
if (LEAVEN_WARNINGS AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(LEAVEN_WARNING_FLAGS -Wall -Wextra)
  if (LEAVEN_WARNINGS_AS_ERRORS)
    list(APPEND LEAVEN_WARNING_FLAGS -Werror)
  endif ()
endif ()

if (LEAVEN_SANITIZE)
  if (NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "LEAVEN_SANITIZE needs GCC or Clang")
  endif ()
  set(leaven_sanitize_flags "-fsanitize=${LEAVEN_SANITIZE}" -fno-omit-frame-pointer)
  if (LEAVEN_SANITIZE MATCHES "undefined")
    list(APPEND leaven_sanitize_flags -fno-sanitize-recover=undefined)
  endif ()
  add_compile_options(${leaven_sanitize_flags})
  add_link_options("-fsanitize=${LEAVEN_SANITIZE}")
  message(STATUS "Leaven: sanitizers ${LEAVEN_SANITIZE}")
endif ()

# The compiled targets defined in \p dir and the folders below it.
function(leaven_collect_targets dir out)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach (sub IN LISTS subdirs)
    leaven_collect_targets("${sub}" sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach ()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# Adds LEAVEN_WARNING_FLAGS to every compiled target of the project whose
# C/C++ sources are all in the source tree (none generated in the build tree).
function(leaven_apply_warnings)
  if (NOT LEAVEN_WARNING_FLAGS)
    return ()
  endif ()
  leaven_collect_targets("${CMAKE_SOURCE_DIR}" targets)
  set(checked)
  foreach (target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if (NOT type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
      continue ()
    endif ()
    get_target_property(sources ${target} SOURCES)
    get_target_property(source_dir ${target} SOURCE_DIR)
    set(own ON)
    foreach (source IN LISTS sources)
      if (source MATCHES "\\$<" OR NOT source MATCHES "\\.(c|cc|cpp|cxx)$")
        continue ()
      endif ()
      get_filename_component(path "${source}" ABSOLUTE BASE_DIR "${source_dir}")
      file(RELATIVE_PATH in_build "${CMAKE_BINARY_DIR}" "${path}")
      if (NOT in_build MATCHES "^\\.\\./")
        set(own OFF)
        break ()
      endif ()
    endforeach ()
    if (own)
      target_compile_options(${target} PRIVATE ${LEAVEN_WARNING_FLAGS})
      list(APPEND checked ${target})
    endif ()
  endforeach ()
  message(STATUS "Leaven: warnings (${LEAVEN_WARNING_FLAGS}) on ${checked}")
endfunction()
