# The ParaView GUI itself on a .dpk: paraview --script=test_paraview_gui.py
# --exit, run under a display (run_with_display.sh). The script writes
# ${WORK}/result.txt; the test passes only if that says OK and the GUI left
# with status 0.
#
#   cmake -DPARAVIEW=paraview -DSCRIPT=test_paraview_gui.py -DPLUGIN_DIR=DIR
#         -DDYNAPACK=dynapack -DINPUT=file.dpk -DWORK=DIR -P paraview_gui_test.cmake
file(REMOVE_RECURSE ${WORK})
set(home ${WORK}/home)

# A fresh HOME: the first start's welcome dialog is modal and would block the
# script; this setting keeps it closed. XDG_CONFIG_HOME too, or Qt would look
# for the settings there when the environment sets it.
file(WRITE ${home}/.config/ParaView/ParaView5.11.0.ini
     "[General]\nGeneralSettings.ShowWelcomeDialog=0\n")

# The counts to expect come from the CLI, not from the plugin under test.
execute_process(COMMAND ${DYNAPACK} info ${INPUT} --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE info)
if(rc OR NOT info MATCHES "\"frames\": ([0-9]+)")
  message(FATAL_ERROR "dynapack info ${INPUT} failed (${rc}): ${info}")
endif()
set(steps ${CMAKE_MATCH_1})
string(REGEX MATCH "\"vertices\": ([0-9]+)" _ "${info}")
set(points ${CMAKE_MATCH_1})

# The plugin through PV_PLUGIN_PATH, as the README has it for the GUI.
# A hung GUI (a dialog waiting for a click) is killed before ctest's TIMEOUT
# so that its output is still printed.
set(result ${WORK}/result.txt)
string(TIMESTAMP started "%s")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env
          HOME=${home} XDG_CONFIG_HOME=${home}/.config PV_PLUGIN_PATH=${PLUGIN_DIR}
          DYNAPACK_GUI_INPUT=${INPUT} DYNAPACK_GUI_STEPS=${steps} DYNAPACK_GUI_POINTS=${points}
          DYNAPACK_GUI_WORK=${WORK} DYNAPACK_GUI_RESULT=${result}
          ${PARAVIEW} --script=${SCRIPT} --exit
  TIMEOUT 240
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(TIMESTAMP finished "%s")
math(EXPR seconds "${finished} - ${started}")

set(report "")
if(EXISTS ${result})
  file(READ ${result} report)
endif()
if(NOT rc STREQUAL "0" OR NOT report MATCHES "^OK\n")
  if(report STREQUAL "")
    set(report "(no result file: the script did not run to its end)\n")
  endif()
  # The GUI's stderr also carries run_with_display.sh's cue to retry on a lost
  # X connection.
  message(FATAL_ERROR "paraview GUI test failed after ${seconds} s (status ${rc}):\n"
                      "${report}--- paraview stdout:\n${out}--- paraview stderr:\n${err}")
endif()
message(STATUS "paraview GUI, ${seconds} s:\n${report}")
