# leaven: the command-line tool, a VTK program on Leaven::Filters. Its options
# come from CLI11 (Debian's libcli11-dev, header-only).
find_package(CLI11 2.1 REQUIRED CONFIG)

add_executable(leaven
  main.cxx
  LeavenCommand.cxx
  LeavenCommands.cxx
  LeavenDiagnostics.cxx)
target_link_libraries(leaven PRIVATE
  Leaven::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOCore
  CLI11::CLI11)
vtk_module_autoinit(TARGETS leaven MODULES Leaven::Filters)
target_compile_definitions(leaven PRIVATE "LEAVEN_VERSION=\"${PROJECT_VERSION}\"")

# build/bin/leaven in the build tree; <prefix>/bin/leaven when installed, finding
# libLeavenFilters relative to itself.
file(RELATIVE_PATH leaven_bin_to_lib
  "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(leaven PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}"
  INSTALL_RPATH "$ORIGIN/${leaven_bin_to_lib}")
install(TARGETS leaven
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
  COMPONENT runtime)
