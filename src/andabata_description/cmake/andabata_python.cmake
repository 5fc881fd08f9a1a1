# Python entry points of the Andabata packages (CFG_EXTRAS of andabata_description, which every
# package with Python nodes depends on). Both run a script under PYTHON_EXECUTABLE, the
# interpreter the workspace is built with (`make build`: .venv, which sees rospy and pybullet),
# whatever `python3` comes first on PATH.

# catkin_install_python(), and the installed copies start with #!${PYTHON_EXECUTABLE} as the
# devel/ relays do (catkin's own keep `#!/usr/bin/env python3`).
function(andabata_install_python)
  cmake_parse_arguments(ARG "" "DESTINATION" "PROGRAMS" ${ARGN})
  catkin_install_python(PROGRAMS ${ARG_PROGRAMS} DESTINATION ${ARG_DESTINATION})
  foreach(program ${ARG_PROGRAMS})
    get_filename_component(name ${program} NAME)
    install(CODE "
      set(script \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${ARG_DESTINATION}/${name}\")
      file(READ \"\${script}\" text)
      string(REGEX REPLACE \"^#![^\\n]*\" \"#!${PYTHON_EXECUTABLE}\" text \"\${text}\")
      file(WRITE \"\${script}\" \"\${text}\")")
  endforeach()
endfunction()

# A relay in devel/lib/<package>/ only, for scripts rostest starts by name (test nodes): found
# by `rosrun`/`<test type=...>`, never installed.
function(andabata_devel_python)
  foreach(program ${ARGN})
    get_filename_component(name ${program} NAME)
    set(PYTHON_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/${program})
    atomic_configure_file(${catkin_EXTRAS_DIR}/templates/script.py.in
      ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/${name} @ONLY)
  endforeach()
endfunction()
