# One target for every DDS wire type. idlc_generate makes an INTERFACE target
# whose generated .c would be compiled again into every consumer; link it
# PRIVATE into one static library so it is compiled once.
idlc_generate(TARGET platoon_idl_gen FILES "${CMAKE_CURRENT_SOURCE_DIR}/platoon.idl"
              WARNINGS no-implicit-extensibility)
add_library(platoon_idl STATIC)
target_link_libraries(platoon_idl PRIVATE platoon_idl_gen PUBLIC CycloneDDS::ddsc)
target_include_directories(platoon_idl
  PUBLIC $<TARGET_PROPERTY:platoon_idl_gen,INTERFACE_INCLUDE_DIRECTORIES>)
set_target_properties(platoon_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(platoon::idl ALIAS platoon_idl)
