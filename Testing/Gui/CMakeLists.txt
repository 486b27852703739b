# Tests of the plugin in ParaView's Qt GUI (label gui; they need an X server,
# so they run under xvfb-run). The display search of xvfb-run starts away from
# its default 99, which other jobs on the machine are likely to race for.
find_program(LEAVEN_XVFB_RUN NAMES xvfb-run DOC "xvfb-run, for the GUI tests")
if (NOT LEAVEN_XVFB_RUN)
  message(STATUS "Leaven: xvfb-run not found, no GUI tests")
  return ()
endif ()
set(leaven_xvfb "${LEAVEN_XVFB_RUN}" -a -s "-screen 0 1024x768x24")

# The paraview GUI running a script: the plugin auto-loads, length defaults,
# display defaults (spheres, colours, camera, the field's centred colour map),
# screenshots in Testing/Temporary.
find_program(LEAVEN_PARAVIEW_GUI NAMES paraview DOC "ParaView's Qt GUI")
if (LEAVEN_PARAVIEW_GUI)
  file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/Temporary")
  add_test(NAME Gui.DisplayDefaults
    COMMAND ${leaven_xvfb} -n 371
            "${LEAVEN_PARAVIEW_GUI}" -dr "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestPluginInGui.py" --exit)
  set_tests_properties(Gui.DisplayDefaults PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=${LEAVEN_PLUGIN_DIR};LEAVEN_GUI_OUTPUT=${CMAKE_BINARY_DIR}/Testing/Temporary"
    PASS_REGULAR_EXPRESSION "LEAVEN-GUI-OK"
    FAIL_REGULAR_EXPRESSION "LEAVEN-GUI-FAILED|Traceback"
    LABELS "gui"
    TIMEOUT 240)

  # A user's clicks (menus, Properties panel, input dialog) replayed by
  # ParaView's own test player; the saved state is checked.
  add_test(NAME Gui.Workflow
    COMMAND "${LEAVEN_SYSTEM_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/TestGuiWorkflow.py"
            "${LEAVEN_XVFB_RUN}" "${LEAVEN_PARAVIEW_GUI}" "${CMAKE_CURRENT_SOURCE_DIR}/LeavenGuiWorkflow.xml"
            "${LEAVEN_PLUGIN_DIR}" "${CMAKE_BINARY_DIR}/Testing/Temporary")
  set_tests_properties(Gui.Workflow PROPERTIES
    LABELS "gui"
    TIMEOUT 300)
endif ()

# The obstacle input dialog, played on ParaView's own dialog classes.
add_executable(TestObstacleInputDialog TestObstacleInputDialog.cxx)
target_link_libraries(TestObstacleInputDialog PRIVATE
  ParaView::pqApplicationComponents ParaView::pqComponents ParaView::pqCore ParaView::pqWidgets
  ParaView::RemotingServerManager ParaView::RemotingCore Qt5::Widgets)
add_dependencies(TestObstacleInputDialog Leaven)
add_test(NAME Gui.ObstacleInputDialog
  COMMAND ${leaven_xvfb} -n 373 "$<TARGET_FILE:TestObstacleInputDialog>" "${LEAVEN_PLUGIN_DIR}/Leaven.so")
set_tests_properties(Gui.ObstacleInputDialog PROPERTIES
  LABELS "gui"
  TIMEOUT 180)

# The help pages: registered with the GUI's help engine, one per filter, with
# every property's documentation.
add_executable(TestPluginHelp TestPluginHelp.cxx)
target_link_libraries(TestPluginHelp PRIVATE
  ParaView::pqApplicationComponents ParaView::pqComponents ParaView::pqCore
  ParaView::RemotingServerManager ParaView::RemotingCore Qt5::Widgets Qt5::Help)
add_dependencies(TestPluginHelp Leaven)
add_test(NAME Gui.PluginHelp
  COMMAND ${leaven_xvfb} -n 375 "$<TARGET_FILE:TestPluginHelp>" "${LEAVEN_PLUGIN_DIR}/Leaven.so")
set_tests_properties(Gui.PluginHelp PROPERTIES
  LABELS "gui"
  TIMEOUT 120)
