add_library(rasterproof_generators generators/scene_gen.cpp)
target_include_directories(rasterproof_generators PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_generators PUBLIC rasterproof_scene rapidcheck
                      PRIVATE rasterproof_warnings)

# Oracle properties over generated scenes: 2000 scenes in the default suite (label property),
# 100000 in the `slow` one (about 35 s in Release).
if(BUILD_TESTING AND TARGET rasterproof_oracles AND TARGET rasterproof_pipeline)
  include(GoogleTest)
  foreach(_kind property slow)
    add_executable(oracles_${_kind}_tests "${CMAKE_SOURCE_DIR}/oracles/tests/property_test.cpp")
    target_link_libraries(oracles_${_kind}_tests PRIVATE rasterproof_oracles rasterproof_pipeline
                          rasterproof_generators GTest::gtest_main rasterproof_warnings)
    gtest_discover_tests(oracles_${_kind}_tests PROPERTIES LABELS ${_kind} DISCOVERY_TIMEOUT 60)
  endforeach()
  target_compile_definitions(oracles_slow_tests PRIVATE RASTERPROOF_SOUNDNESS_CASES=100000)
  foreach(_kind property slow)
    target_compile_definitions(oracles_${_kind}_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
endif()

# Debugging aid: judge generated seeds on the clean reference (fuzz/tools/judge_seed.cpp).
if(TARGET rasterproof_oracles AND TARGET rasterproof_pipeline)
  add_executable(judge_seed tools/judge_seed.cpp)
  target_link_libraries(judge_seed PRIVATE rasterproof_oracles rasterproof_pipeline
                        rasterproof_generators rasterproof_warnings)
endif()
