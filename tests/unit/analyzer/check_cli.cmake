# cmake -DANALYZER=... -DARGS="mjls --case f.json" -DEXPECT_CODE=2 -DEXPECT_REGEX="re1@@re2" -P check_cli.cmake
# Runs the analyzer, checks its exit code and that stdout + stderr match every regex.
separate_arguments(args UNIX_COMMAND "${ARGS}")
execute_process(COMMAND "${ANALYZER}" ${args}
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
                WORKING_DIRECTORY "${WORKDIR}")
set(all "${out}${err}")
if(NOT code STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "analyzer ${ARGS}: exit code ${code}, expected ${EXPECT_CODE}\n--- stdout\n${out}\n--- stderr\n${err}")
endif()
string(REPLACE "@@" ";" regexes "${EXPECT_REGEX}")
foreach(re IN LISTS regexes)
  if(NOT all MATCHES "${re}")
    message(FATAL_ERROR "analyzer ${ARGS}: output does not match '${re}'\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
endforeach()
