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
  add_executable(property_tests tests/property_test.cpp)
  target_link_libraries(property_tests PRIVATE rasterproof_properties GTest::gtest_main rasterproof_warnings)
  set(_out "${CMAKE_BINARY_DIR}/counterexamples")
  # Each set's labels and environment are lists, which cannot pass through gtest_discover_tests'
  # PROPERTIES (they would be flattened: the second entry becomes a property name, so the
  # `vulkan.*` tests ran on the reference without the `vulkan` label). The discovered test lists
  # get theirs from a CTest include file instead, as targets/ does.
  # - reference.*: against the reference pipeline (>= 100 cases each), label property;
  # - vulkan.*: against lavapipe through Vulkan (skips with the reason when no Vulkan device is
  #   present), labels property;vulkan. The differential property on lavapipe is not in this set
  #   yet: it finds violations still being classified (docs/properties.md, "Known open
  #   findings"); `ctest -L vulkan-differential` runs it;
  # - slow.*: 10k cases each (`ctest -L slow`).
  gtest_discover_tests(property_tests TEST_PREFIX "reference." TEST_LIST property_tests_reference
    DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(property_tests TEST_PREFIX "vulkan." TEST_FILTER "-*differential*"
    TEST_LIST property_tests_vulkan DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(property_tests TEST_PREFIX "vulkan-differential." TEST_FILTER "*differential*"
    TEST_LIST property_tests_vulkan_differential DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(property_tests TEST_PREFIX "slow." TEST_LIST property_tests_slow DISCOVERY_TIMEOUT 60)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/property_tests_properties.cmake"
    "if(DEFINED property_tests_reference)\n"
    "  set_tests_properties(\${property_tests_reference} PROPERTIES LABELS property\n"
    "    ENVIRONMENT \"RASTERPROOF_TARGET=reference;RASTERPROOF_PROPERTY_OUT=${_out}/reference\")\n"
    "endif()\n"
    "if(DEFINED property_tests_vulkan)\n"
    "  set_tests_properties(\${property_tests_vulkan} PROPERTIES LABELS \"property;vulkan\"\n"
    "    ENVIRONMENT \"RASTERPROOF_TARGET=vulkan;RASTERPROOF_PROPERTY_OUT=${_out}/vulkan\")\n"
    "endif()\n"
    "if(DEFINED property_tests_vulkan_differential)\n"
    "  set_tests_properties(\${property_tests_vulkan_differential} PROPERTIES LABELS vulkan-differential\n"
    "    ENVIRONMENT \"RASTERPROOF_TARGET=vulkan;RASTERPROOF_PROPERTY_OUT=${_out}/vulkan\")\n"
    "endif()\n"
    "if(DEFINED property_tests_slow)\n"
    "  set_tests_properties(\${property_tests_slow} PROPERTIES LABELS \"property;slow\"\n"
    "    ENVIRONMENT \"RASTERPROOF_TARGET=reference;RASTERPROOF_PROPERTY_CASES=10000;RASTERPROOF_PROPERTY_OUT=${_out}/slow\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               "${CMAKE_CURRENT_BINARY_DIR}/property_tests_properties.cmake")

  add_executable(property_fault_tests tests/fault_kill_test.cpp)
  target_link_libraries(property_fault_tests PRIVATE rasterproof_properties GTest::gtest_main rasterproof_warnings)
  gtest_discover_tests(property_fault_tests TEST_PREFIX "faults." PROPERTIES LABELS property
    ENVIRONMENT "RASTERPROOF_PROPERTY_OUT=${_out}/faults" DISCOVERY_TIMEOUT 60)
endif()
