# platoon::dds: a small RAII C++ layer over the Cyclone DDS C API, typed by
# the descriptors idlc generates from idl/platoon.idl.
add_library(platoon_dds STATIC src/error.cpp src/entity.cpp src/qos.cpp src/participant.cpp
            src/waitset.cpp src/convert.cpp
            src/stop_signal.cpp src/app_main.cpp)
target_include_directories(platoon_dds PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(platoon_dds PUBLIC platoon::idl platoon::core CycloneDDS::ddsc spdlog::spdlog fmt::fmt
                      CLI11::CLI11
                      PRIVATE platoon::warnings)
add_library(platoon::dds ALIAS platoon_dds)
