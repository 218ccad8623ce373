# Property suites: RapidCheck properties runnable against any target (RASTERPROOF_TARGET).
add_library(rasterproof_properties
  harness.cpp
  scenes.cpp
  registry.cpp
  coverage_props.cpp
  fragment_props.cpp
  attribute_props.cpp
  differential_props.cpp
)
target_include_directories(rasterproof_properties PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_properties PUBLIC rasterproof_targets rasterproof_oracles rasterproof_generators rapidcheck
                      PRIVATE rasterproof_warnings)

if(BUILD_TESTING)
  include(GoogleTest)
  add_executable(property_tests tests/property_test.cpp tests/known_failures_test.cpp)
  target_link_libraries(property_tests PRIVATE rasterproof_properties GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(property_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set(_out "${CMAKE_BINARY_DIR}/counterexamples")
  # Against the reference pipeline (>= 100 cases each).
  gtest_discover_tests(property_tests TEST_PREFIX "reference."
    PROPERTIES LABELS property ENVIRONMENT "RASTERPROOF_TARGET=reference;RASTERPROOF_PROPERTY_OUT=${_out}/reference"
    DISCOVERY_TIMEOUT 60)
  # Against lavapipe through Vulkan (skips with the reason when no Vulkan device is present).
  # The differential property on lavapipe is not in this set yet: one violation class found on
  # it is still unclassified (docs/properties.md, "Known open findings"); run it with
  # `ctest -L vulkan-differential`. Its cases matching a known failure of lavapipe
  # (docs/known-failures.md) are tagged, not failed.
  gtest_discover_tests(property_tests TEST_PREFIX "vulkan."
    TEST_FILTER "-*differential*"
    PROPERTIES LABELS "property;vulkan" ENVIRONMENT "RASTERPROOF_TARGET=vulkan;RASTERPROOF_PROPERTY_OUT=${_out}/vulkan"
    DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(property_tests TEST_PREFIX "vulkan-differential."
    TEST_FILTER "*differential*"
    PROPERTIES LABELS "vulkan-differential" ENVIRONMENT "RASTERPROOF_TARGET=vulkan;RASTERPROOF_PROPERTY_OUT=${_out}/vulkan"
    DISCOVERY_TIMEOUT 60)
  # 10k cases each: `ctest -L slow` (not part of the default run).
  gtest_discover_tests(property_tests TEST_PREFIX "slow."
    PROPERTIES LABELS "property;slow" ENVIRONMENT "RASTERPROOF_TARGET=reference;RASTERPROOF_PROPERTY_CASES=10000;RASTERPROOF_PROPERTY_OUT=${_out}/slow"
    DISCOVERY_TIMEOUT 60)

  add_executable(property_fault_tests tests/fault_kill_test.cpp)
  target_link_libraries(property_fault_tests PRIVATE rasterproof_properties GTest::gtest_main rasterproof_warnings)
  gtest_discover_tests(property_fault_tests TEST_PREFIX "faults." PROPERTIES LABELS property
    ENVIRONMENT "RASTERPROOF_PROPERTY_OUT=${_out}/faults" DISCOVERY_TIMEOUT 60)
endif()
