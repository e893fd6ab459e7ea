# Warnings are an INTERFACE target that every project target links PRIVATE.
add_library(platoon_warnings INTERFACE)
add_library(platoon::warnings ALIAS platoon_warnings)
target_compile_options(platoon_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wsign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
    -Wimplicit-fallthrough>
  $<$<BOOL:${PLATOON_WARNINGS_AS_ERRORS}>:-Werror>)
