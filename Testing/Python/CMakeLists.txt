# Python tests: pvpython with the plugin (ParaView builds), or the wrapped
# modules in VTK's Python (plain VTK builds).

# DYNAPACK_CHICKEN_ARCHIVE and the readme_chicken fixture (WORK/chicken.dpk
# made by the CLI) come from Testing/VTK.

if(DYNAPACK_WITH_PARAVIEW AND DYNAPACK_HAVE_CHICKEN)
  # Debian's ParaView renders through X even offscreen: give it a virtual
  # display of its own when Xvfb is there (run_with_display.sh says how).
  find_program(DYNAPACK_XVFB Xvfb)
  find_program(DYNAPACK_XDPYINFO xdpyinfo)
  set(_dynapack_display_wrapper)
  if(DYNAPACK_XVFB AND DYNAPACK_XDPYINFO)
    set(_dynapack_display_wrapper "${CMAKE_CURRENT_SOURCE_DIR}/run_with_display.sh")
  endif()
  add_test(NAME paraview_plugin_chicken
    COMMAND ${_dynapack_display_wrapper}
            "$<TARGET_FILE:ParaView::pvpython>" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/test_paraview_plugin.py"
            --plugin "$<TARGET_FILE:Dynapack>"
            --archive "${DYNAPACK_CHICKEN_ARCHIVE}"
            --work "${CMAKE_CURRENT_BINARY_DIR}/paraview_plugin")
  # One ParaView with a display at a time: the two-core machine is loaded enough.
  set_tests_properties(paraview_plugin_chicken PROPERTIES
    TIMEOUT 600
    RESOURCE_LOCK dynapack_virtual_display)

  # Point and cell fields made with ParaView's sources and filters: a
  # multiblock of unstructured grids saved, read back, selected.
  add_test(NAME paraview_plugin_fields
    COMMAND ${_dynapack_display_wrapper}
            "$<TARGET_FILE:ParaView::pvpython>" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/test_paraview_fields.py"
            --plugin "$<TARGET_FILE:Dynapack>"
            --work "${CMAKE_CURRENT_BINARY_DIR}/paraview_fields")
  set_tests_properties(paraview_plugin_fields PROPERTIES
    TIMEOUT 600
    RESOURCE_LOCK dynapack_virtual_display)

  if(TARGET dynapack-fields-bench)
    add_test(NAME bench_fields_paraview_case
      COMMAND ${_dynapack_display_wrapper} ${CMAKE_COMMAND}
              -DPVPYTHON=$<TARGET_FILE:ParaView::pvpython>
              -DSCRIPT=${PROJECT_SOURCE_DIR}/Tools/bench/make_paraview_case.py
              -DFIELDS_BENCH=$<TARGET_FILE:dynapack-fields-bench>
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/paraview_case
              -P ${CMAKE_CURRENT_SOURCE_DIR}/paraview_case_bench.cmake)
    set_tests_properties(bench_fields_paraview_case PROPERTIES
      TIMEOUT 600
      RESOURCE_LOCK dynapack_virtual_display)
  endif()

  # The README's pvpython session, as written, with the plugin found through
  # PV_PLUGIN_PATH.
  add_test(NAME readme_pvpython_session
    COMMAND ${_dynapack_display_wrapper}
            "$<TARGET_FILE:ParaView::pvpython>" --force-offscreen-rendering
            "${PROJECT_SOURCE_DIR}/docs/examples/pvpython_session.py"
    WORKING_DIRECTORY "${DYNAPACK_README_WORK}")
  set_tests_properties(readme_pvpython_session PROPERTIES
    FIXTURES_REQUIRED readme_chicken
    RESOURCE_LOCK dynapack_virtual_display
    ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:Dynapack>")

  # The paraview GUI itself (--script, then --exit) on a golden file: File >
  # Open's filters, its time steps, a render, Save Data and the copy read back.
  # The GUI needs a real X server, so only with the wrapper's Xvfb.
  if(_dynapack_display_wrapper AND TARGET ParaView::paraview)
    add_test(NAME paraview_gui
      COMMAND ${_dynapack_display_wrapper} ${CMAKE_COMMAND}
              -DPARAVIEW=$<TARGET_FILE:ParaView::paraview>
              -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/test_paraview_gui.py
              -DPLUGIN_DIR=$<TARGET_FILE_DIR:Dynapack>
              -DDYNAPACK=$<TARGET_FILE:dynapack>
              -DINPUT=${PROJECT_SOURCE_DIR}/Testing/Data/golden-elp.dpk
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/paraview_gui
              -P ${CMAKE_CURRENT_SOURCE_DIR}/paraview_gui_test.cmake)
    set_tests_properties(paraview_gui PROPERTIES
      TIMEOUT 300
      RESOURCE_LOCK dynapack_virtual_display)
  endif()

  # pvbatch under MPI: the reader feeds process 0, the writer gathers there.
  if(MPIEXEC_EXECUTABLE)
    add_test(NAME paraview_plugin_mpi
      COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
              "$<TARGET_FILE:ParaView::pvbatch>" --sym ${MPIEXEC_POSTFLAGS}
              "${CMAKE_CURRENT_SOURCE_DIR}/test_paraview_mpi.py"
              --plugin "$<TARGET_FILE:Dynapack>" --input chicken.dpk
      WORKING_DIRECTORY "${DYNAPACK_README_WORK}")
    # Open MPI refuses root (CI containers) without these.
    set_tests_properties(paraview_plugin_mpi PROPERTIES
      FIXTURES_REQUIRED readme_chicken
      TIMEOUT 300
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
  # Pieces (format 2.2) under MPI: a 4-piece file made in serial pvpython
  # (the writer's NumberOfPieces) with serial reads of it, then read by pvbatch
  # on 2 processes and by a 2-process pvserver with a pvpython client; and a
  # redistributed input written by pvbatch on 2 processes, one piece each.
  set(_dynapack_pieces "${CMAKE_CURRENT_SOURCE_DIR}/test_paraview_pieces.py"
      --plugin "$<TARGET_FILE:Dynapack>" --work "${CMAKE_CURRENT_BINARY_DIR}/paraview_pieces")
  add_test(NAME paraview_pieces_make
    COMMAND ${_dynapack_display_wrapper}
            "$<TARGET_FILE:ParaView::pvpython>" --force-offscreen-rendering ${_dynapack_pieces} make
            --input "${DYNAPACK_README_WORK}/chicken.dpk")
  set_tests_properties(paraview_pieces_make PROPERTIES
    FIXTURES_REQUIRED readme_chicken
    FIXTURES_SETUP dynapack_pieces4
    TIMEOUT 120
    RESOURCE_LOCK dynapack_virtual_display)
  if(MPIEXEC_EXECUTABLE)
    set(_dynapack_mpi_environment "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    foreach(mode IN ITEMS read write)
      add_test(NAME paraview_pieces_mpi_${mode}
        COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                "$<TARGET_FILE:ParaView::pvbatch>" --sym ${MPIEXEC_POSTFLAGS} ${_dynapack_pieces} ${mode})
      set_tests_properties(paraview_pieces_mpi_${mode} PROPERTIES
        TIMEOUT 120
        ENVIRONMENT "${_dynapack_mpi_environment}")
    endforeach()
    set_tests_properties(paraview_pieces_mpi_read PROPERTIES FIXTURES_REQUIRED dynapack_pieces4)
    if(TARGET ParaView::pvserver)
      add_test(NAME paraview_pieces_client_server
        COMMAND ${_dynapack_display_wrapper}
                "$<TARGET_FILE:ParaView::pvpython>" --force-offscreen-rendering ${_dynapack_pieces} client
                --mpiexec "${MPIEXEC_EXECUTABLE}" --pvserver "$<TARGET_FILE:ParaView::pvserver>")
      set_tests_properties(paraview_pieces_client_server PROPERTIES
        FIXTURES_REQUIRED dynapack_pieces4
        TIMEOUT 120
        RESOURCE_LOCK dynapack_virtual_display
        ENVIRONMENT "${_dynapack_mpi_environment}")
    endif()
  endif()
elseif(DYNAPACK_VTK_PYTHONPATH)
  add_test(NAME vtk_python_module
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_python.py"
            "${CMAKE_CURRENT_BINARY_DIR}/vtk_python")
  set_tests_properties(vtk_python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${DYNAPACK_VTK_PYTHONPATH}")
endif()
