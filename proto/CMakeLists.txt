# One target for every file format (scenario, profile).
add_library(platoon_proto STATIC)
protobuf_generate(TARGET platoon_proto
                  PROTOS "${CMAKE_CURRENT_SOURCE_DIR}/platoon_config.proto"
                  IMPORT_DIRS "${CMAKE_CURRENT_SOURCE_DIR}"
                  PROTOC_OUT_DIR "${CMAKE_CURRENT_BINARY_DIR}")
target_include_directories(platoon_proto PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(platoon_proto PUBLIC protobuf::libprotobuf)
set_target_properties(platoon_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(platoon::proto ALIAS platoon_proto)
