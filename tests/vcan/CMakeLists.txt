# SocketCAN tests in a qemu VM (label "vcan"): the host kernel has no AF_CAN
# and no KVM (DESIGN.md section 7). vcan_vm.sh installs its host packages,
# caches Debian's kernel, builds a busybox initramfs with the CAN modules,
# can-utils and these binaries, and turns the guest's marker into the result.
add_executable(vcan-probe vcan_probe.cpp)
target_link_libraries(vcan-probe PRIVATE platoon::can platoon::dds platoon::core CLI11::CLI11
                      platoon::warnings)

set(PLATOON_VCAN_BINS $<TARGET_FILE:can-gateway> $<TARGET_FILE:ecu-emulator>
    $<TARGET_FILE:vcan-probe> $<TARGET_FILE:channel-emulator> $<TARGET_FILE:vehicle-agent>)
set(PLATOON_VCAN_WORK "${CMAKE_CURRENT_BINARY_DIR}/vm")

function(platoon_vcan_test name guest)
  add_test(NAME ${name}
           COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/vcan_vm.sh"
                   --work-dir "${PLATOON_VCAN_WORK}"
                   --guest "${CMAKE_CURRENT_SOURCE_DIR}/${guest}"
                   --data "${CMAKE_CURRENT_SOURCE_DIR}/hil-short.textproto"
                   --timeout 480
                   --bins ${PLATOON_VCAN_BINS})
  # The kernel download and the cache are shared: one VM test at a time.
  # RUN_SERIAL: the guest runs realtime on emulated CPUs; sharing the host
  # with other tests starves it (seen: 746 deadline misses, HIL gap lost).
  set_tests_properties(${name} PROPERTIES LABELS vcan TIMEOUT 600 RESOURCE_LOCK vcan_cache
                       RUN_SERIAL TRUE)
endfunction()

platoon_vcan_test(vcan.gateway guest_gateway.sh)
platoon_vcan_test(vcan.e2e guest_e2e.sh)
