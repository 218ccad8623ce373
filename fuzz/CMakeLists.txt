add_library(rasterproof_generators generators/scene_gen.cpp generators/distributions.cpp generators/state_space.cpp
            campaign_scene.cpp)
target_include_directories(rasterproof_generators PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_generators PUBLIC rasterproof_scene rapidcheck
                      PRIVATE rasterproof_warnings)

# Reduction of failing scenes (fuzz/reduce.hpp).
add_library(rasterproof_reduce reduce.cpp)
target_include_directories(rasterproof_reduce PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_reduce PUBLIC rasterproof_generators rasterproof_scene PRIVATE rasterproof_warnings)

# The known failures of targets, matched against judged renderings (fuzz/known_failures.hpp).
if(TARGET rasterproof_oracles AND TARGET rasterproof_pipeline)
  add_library(rasterproof_known_failures known_failures.cpp)
  target_include_directories(rasterproof_known_failures PUBLIC "${CMAKE_SOURCE_DIR}")
  target_link_libraries(rasterproof_known_failures PUBLIC rasterproof_oracles rasterproof_pipeline rasterproof_scene
                        PRIVATE rasterproof_warnings)
endif()

# Oracle properties over generated scenes: 2000 scenes in the default suite (label property),
# 100000 in the `slow` one (about 35 s in Release).
if(BUILD_TESTING AND TARGET rasterproof_oracles AND TARGET rasterproof_pipeline)
  include(GoogleTest)
  foreach(_kind property slow)
    add_executable(oracles_${_kind}_tests "${CMAKE_SOURCE_DIR}/oracles/tests/property_test.cpp")
    target_link_libraries(oracles_${_kind}_tests PRIVATE rasterproof_oracles rasterproof_pipeline
                          rasterproof_generators GTest::gtest_main rasterproof_warnings)
    # Prefixed: the two executables hold the same test names, and a label set by name would
    # otherwise reach both (the default suite would run none of these).
    gtest_discover_tests(oracles_${_kind}_tests TEST_PREFIX "${_kind}." PROPERTIES LABELS ${_kind} DISCOVERY_TIMEOUT 60)
  endforeach()
  target_compile_definitions(oracles_slow_tests PRIVATE RASTERPROOF_SOUNDNESS_CASES=100000)
  foreach(_kind property slow)
    target_compile_definitions(oracles_${_kind}_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
endif()

# The distributions' own tests (fuzz/tests/generator_test.cpp): validity, features == drawn,
# defining properties, enum coverage, shrinking.
if(BUILD_TESTING)
  include(GoogleTest)
  add_executable(generator_tests tests/generator_test.cpp)
  target_link_libraries(generator_tests PRIVATE rasterproof_generators GTest::gtest_main rasterproof_warnings)
  gtest_discover_tests(generator_tests PROPERTIES LABELS property DISCOVERY_TIMEOUT 60)
endif()

# Oracle soundness over each distribution and the mixture (fuzz/tests/soundness_test.cpp):
# 2000 scenes a distribution and 2000 of the mixture in the default suite, 20000 / 100000 in the
# `slow` one.
if(BUILD_TESTING AND TARGET rasterproof_oracles AND TARGET rasterproof_pipeline)
  foreach(_kind property slow)
    add_executable(generator_soundness_${_kind}_tests tests/soundness_test.cpp)
    target_link_libraries(generator_soundness_${_kind}_tests PRIVATE rasterproof_oracles rasterproof_pipeline
                          rasterproof_generators rasterproof_reduce GTest::gtest_main rasterproof_warnings)
    target_compile_definitions(generator_soundness_${_kind}_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    gtest_discover_tests(generator_soundness_${_kind}_tests TEST_PREFIX "${_kind}." PROPERTIES LABELS ${_kind}
                         DISCOVERY_TIMEOUT 60)
  endforeach()
  target_compile_definitions(generator_soundness_slow_tests PRIVATE RASTERPROOF_SOUNDNESS_CASES=20000
                             RASTERPROOF_SOUNDNESS_MIXTURE_CASES=100000)
endif()

# The judge's fast pass against the full evaluation (fuzz/tests/fast_pass_test.cpp).
if(BUILD_TESTING AND TARGET rasterproof_oracles AND TARGET rasterproof_pipeline)
  add_executable(fast_pass_tests tests/fast_pass_test.cpp)
  target_link_libraries(fast_pass_tests PRIVATE rasterproof_oracles rasterproof_pipeline rasterproof_generators
                        GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(fast_pass_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(fast_pass_tests PROPERTIES LABELS property DISCOVERY_TIMEOUT 60)
endif()

# Debugging aid: judge generated seeds on the clean reference (fuzz/tools/judge_seed.cpp).
if(TARGET rasterproof_oracles AND TARGET rasterproof_pipeline)
  add_executable(judge_seed tools/judge_seed.cpp)
  target_link_libraries(judge_seed PRIVATE rasterproof_oracles rasterproof_pipeline
                        rasterproof_generators rasterproof_warnings)
endif()

# Debugging aid: digests of the reference render of generated scenes (fuzz/tools/render_digests.cpp).
if(TARGET rasterproof_pipeline)
  add_executable(render_digests tools/render_digests.cpp)
  target_link_libraries(render_digests PRIVATE rasterproof_pipeline rasterproof_generators rasterproof_warnings)
endif()

# The reducer (fuzz/tests/reduce_test.cpp).
if(BUILD_TESTING)
  add_executable(reduce_tests tests/reduce_test.cpp)
  target_link_libraries(reduce_tests PRIVATE rasterproof_reduce GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(reduce_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(reduce_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# The libFuzzer targets (fuzz/libfuzzer/, docs/fuzzing.md "libFuzzer targets").
if(RASTERPROOF_LIBFUZZER)
  add_subdirectory(libfuzzer)
endif()

# The state space and its covering array (fuzz/tests/state_space_test.cpp).
if(BUILD_TESTING)
  add_executable(state_space_tests tests/state_space_test.cpp)
  target_link_libraries(state_space_tests PRIVATE rasterproof_generators GTest::gtest_main rasterproof_warnings)
  gtest_discover_tests(state_space_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# The banded (multithreaded) reference render against the one-band render on the goldens and
# campaign scenes (fuzz/tests/banded_render_test.cpp).
if(BUILD_TESTING AND TARGET rasterproof_pipeline)
  add_executable(banded_render_tests tests/banded_render_test.cpp)
  target_link_libraries(banded_render_tests PRIVATE rasterproof_pipeline rasterproof_generators GTest::gtest_main
                        rasterproof_warnings)
  target_compile_definitions(banded_render_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(banded_render_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  # The lane kernels against the scalar code (fuzz/tests/lane_kernels_test.cpp).
  add_executable(lane_kernels_tests tests/lane_kernels_test.cpp)
  target_link_libraries(lane_kernels_tests PRIVATE rasterproof_pipeline rasterproof_generators GTest::gtest_main
                        rasterproof_warnings)
  target_compile_definitions(lane_kernels_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(lane_kernels_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
