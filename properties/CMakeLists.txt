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
target_link_libraries(rasterproof_properties PUBLIC rasterproof_targets rasterproof_oracles rasterproof_generators
                      rasterproof_known_failures rasterproof_reduce rapidcheck
                      PRIVATE rasterproof_warnings)

if(BUILD_TESTING)
  include(GoogleTest)
  add_executable(property_tests tests/property_test.cpp tests/known_failures_test.cpp)
  target_link_libraries(property_tests PRIVATE rasterproof_properties rasterproof_gate GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(property_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set(_out "${CMAKE_BINARY_DIR}/counterexamples")
  # Each run of the suite. Lists (two labels, several variables) cannot pass through
  # gtest_discover_tests' PROPERTIES (they split into property/value pairs), so a CTest include
  # file sets them on the discovered tests, as targets/CMakeLists.txt does. Vulkan runs: no leak
  # detection (the driver is unloaded at vkDestroyInstance, cli_test.sh).
  set(_props "${CMAKE_CURRENT_BINARY_DIR}/property_tests_properties.cmake")
  file(WRITE "${_props}" "")
  function(rasterproof_property_run prefix filter labels env)
    string(REPLACE "-" "_" _var "property_tests_${prefix}")
    gtest_discover_tests(property_tests TEST_PREFIX "${prefix}." TEST_FILTER "${filter}"
      TEST_LIST ${_var} DISCOVERY_TIMEOUT 60)
    file(APPEND "${_props}" "if(DEFINED ${_var})\n  set_tests_properties(\${${_var}} PROPERTIES "
         "LABELS \"${labels}\" ENVIRONMENT \"${env}\")\nendif()\n")
  endfunction()
  set(_vk_env "RASTERPROOF_TARGET=vulkan;RASTERPROOF_PROPERTY_OUT=${_out}/vulkan;ASAN_OPTIONS=detect_leaks=0")
  # Against the reference pipeline (>= 100 cases each).
  rasterproof_property_run(reference "*" property
    "RASTERPROOF_TARGET=reference;RASTERPROOF_PROPERTY_OUT=${_out}/reference")
  # Against lavapipe (skips with the reason when no Vulkan device is present), the differential
  # property included (100 cases): its cases matching a known failure of lavapipe
  # (docs/known-failures.md) are tagged, not failed; every other violation fails. Alone:
  # `ctest -R 'vulkan\..*differential'` (docs/properties.md).
  rasterproof_property_run(vulkan "*" "property;vulkan" "${_vk_env}")
  # 10k cases each: `ctest -L slow` (not part of the default run).
  rasterproof_property_run(slow "*" "property;slow"
    "RASTERPROOF_TARGET=reference;RASTERPROOF_PROPERTY_CASES=10000;RASTERPROOF_PROPERTY_OUT=${_out}/slow")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_props}")
  # A property whose every scene needs features the target lacks is a Skip with the reason, not
  # a failure (stencil-laws on a target of triangles alone).
  add_test(NAME property_skip_tests
           COMMAND property_tests --gtest_filter=All/PropertyTest.Holds/stencil_laws)
  set_tests_properties(property_skip_tests PROPERTIES LABELS property
    ENVIRONMENT "RASTERPROOF_TARGET=exec:${CMAKE_CURRENT_SOURCE_DIR}/tests/triangles_only_target.sh;RASTERPROOF_CLI=$<TARGET_FILE:rasterproof>;RASTERPROOF_PROPERTY_OUT=${_out}/skip"
    PASS_REGULAR_EXPRESSION "stencil-laws does not apply to exec:.*feature 'stencil_buffer' not supported")

  # The spec device: `rasterproof exec-adapter --binary32-attributes --unorm-truncate`, a
  # conformant device under the spec profile (float interpolation, UNORM truncation). Its unit
  # tests (the 1/255 one ULP low, truncated to 0, permitted by the judge), and the properties that
  # used to assume exact codes run against it (25 cases each; docs/properties.md).
  add_executable(property_spec_device_tests tests/spec_device_test.cpp)
  target_link_libraries(property_spec_device_tests PRIVATE rasterproof_properties GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(property_spec_device_tests PRIVATE RASTERPROOF_CLI_PATH="$<TARGET_FILE:rasterproof>")
  add_dependencies(property_spec_device_tests rasterproof)
  gtest_discover_tests(property_spec_device_tests TEST_PREFIX "spec_device." PROPERTIES LABELS property
    DISCOVERY_TIMEOUT 60)
  # A process a scene through the exec protocol: once per suite run, not under the sanitizer
  # build (whose property tests run the same code against the reference in-process).
  if(NOT RASTERPROOF_SANITIZE)
    add_test(NAME property_spec_device_suite
             COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/tests/spec_device_suite.sh" "$<TARGET_FILE:property_tests>"
                     "$<TARGET_FILE:rasterproof>" "${_out}/spec-device")
    set_tests_properties(property_spec_device_suite PROPERTIES LABELS property TIMEOUT 900)
  endif()

  add_executable(property_fault_tests tests/fault_kill_test.cpp)
  target_link_libraries(property_fault_tests PRIVATE rasterproof_properties GTest::gtest_main rasterproof_warnings)
  gtest_discover_tests(property_fault_tests TEST_PREFIX "faults." PROPERTIES LABELS property
    ENVIRONMENT "RASTERPROOF_PROPERTY_OUT=${_out}/faults" DISCOVERY_TIMEOUT 60)
endif()
