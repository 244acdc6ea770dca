# cmake -DDRUMCA=PROGRAM -DSHELL=bash|zsh -DOUT=FILE -P completion.cmake:
# writes the program's completion script for SHELL into OUT (a build
# step: the scripts come from the settings table, never by hand).
execute_process(COMMAND ${DRUMCA} completion ${SHELL} OUTPUT_FILE ${OUT}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${OUT})
  message(FATAL_ERROR "${DRUMCA} completion ${SHELL} exited ${rc}")
endif()
