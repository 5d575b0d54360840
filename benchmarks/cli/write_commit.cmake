# Writes OUT, a header defining STEPBENCH_COMMIT as SOURCE_DIR's git HEAD
# ("unknown" outside a git checkout); leaves OUT untouched when unchanged
# so nothing rebuilds for nothing.
execute_process(COMMAND git -C ${SOURCE_DIR} rev-parse HEAD
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE failed ERROR_QUIET)
if(failed OR commit STREQUAL "")
  set(commit unknown)
endif()
set(content "#define STEPBENCH_COMMIT \"${commit}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL content)
  file(WRITE ${OUT} "${content}")
endif()
