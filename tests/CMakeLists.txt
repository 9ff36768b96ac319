# Test tiers: unit (pure code), component (against hal/mock and the sim parts, with injected faults), sil (whole firmware on the simulated dog).
find_package(GTest REQUIRED)
include(GoogleTest)

function(gd_test name tier)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main gd_warnings)
  target_compile_definitions(${name} PRIVATE GUIDEDOG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GUIDEDOG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${tier}." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${tier} SKIP_RETURN_CODE 77)
endfunction()

add_subdirectory(unit)
add_subdirectory(component)
add_subdirectory(sil)
add_subdirectory(vm)
if(GUIDEDOG_BENCH)
  add_subdirectory(bench)
endif()

# The cross build (aarch64, linux board) runs the unit tier under qemu-aarch64-static, and the device's
# binary itself once: it starts and validates the shipped device configuration.
if(CMAKE_CROSSCOMPILING)
  add_test(NAME unit.guidedog_aarch64_check_config COMMAND guidedog check-config ${PROJECT_SOURCE_DIR}/hal/linux/config/device.yaml)
  set_tests_properties(unit.guidedog_aarch64_check_config PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "device.yaml: OK")
endif()
