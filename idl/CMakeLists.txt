# One target for every DDS wire type.
idlc_generate(TARGET platoon_idl_gen FILES "${CMAKE_CURRENT_SOURCE_DIR}/platoon.idl"
              WARNINGS no-implicit-extensibility)
add_library(platoon_idl INTERFACE)
target_link_libraries(platoon_idl INTERFACE platoon_idl_gen CycloneDDS::ddsc)
add_library(platoon::idl ALIAS platoon_idl)
