# The fields bench on a case made with ParaView's sources and filters
# (Tools/bench/make_paraview_case.py, small): every method runs and every
# Dynapack decode is checked.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${PVPYTHON} --force-offscreen-rendering ${SCRIPT} ${WORK}/case --frames 6 --resolution 40
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "make_paraview_case.py failed (${rc})")
endif()
execute_process(COMMAND ${FIELDS_BENCH} --cases none --modes lossless,rel:1e-3 ${WORK}/case/paraview-wave.pvd
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "dynapack-fields-bench failed (${rc})")
endif()
