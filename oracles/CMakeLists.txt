# The exact core (CGAL, GMP, MPFR) is its own library so that CGAL's compile flags
# (-frounding-math) and templates stay in one translation unit.
add_library(rasterproof_oracles_exact STATIC exact.cpp)
target_include_directories(rasterproof_oracles_exact PUBLIC "${CMAKE_SOURCE_DIR}")
# CGAL is header-only and needed to compile exact.cpp alone: the installed library links GMP and
# MPFR and needs no CGAL (cmake/package.cmake).
target_link_libraries(rasterproof_oracles_exact PRIVATE $<BUILD_INTERFACE:CGAL::CGAL> gmp mpfr rasterproof_warnings)

add_library(rasterproof_oracles
  profile.cpp
  geometry.cpp
  primitive_setup.cpp
  vertex_setup.cpp
  envelope.cpp
  envelope_setup.cpp
  fast_pass.cpp
  scenarios.cpp
  judge.cpp
  judge_explain.cpp
  judge_rgba8.cpp
  judge_multisample.cpp
  multisample.cpp
  lighting.cpp
  lighting_point.cpp
  texture_envelope.cpp
  displacement.cpp
  bump.cpp
  shadow.cpp
)
target_include_directories(rasterproof_oracles PUBLIC "${CMAKE_SOURCE_DIR}")
# interval.hpp's error-free products need a*b + c evaluated as two roundings (never an FMA).
target_compile_options(rasterproof_oracles PUBLIC -ffp-contract=off)
target_link_libraries(rasterproof_oracles
  PUBLIC rasterproof_scene
  PRIVATE rasterproof_oracles_exact gmp mpfr rasterproof_warnings)

if(BUILD_TESTING AND TARGET rasterproof_pipeline)
  include(GoogleTest)
  add_executable(oracles_tests
    tests/coverage_test.cpp
    tests/defect_emulation_test.cpp
    tests/envelope_test.cpp
    tests/faults_kill_test.cpp
    tests/texture_test.cpp
    tests/tightness_test.cpp
    tests/view_volume_clip_test.cpp
  )
  target_link_libraries(oracles_tests PRIVATE rasterproof_oracles rasterproof_oracles_exact
                        rasterproof_pipeline GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(oracles_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(oracles_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

  # The property suites over generated scenes are defined in fuzz/CMakeLists.txt (after the
  # generators exist).
endif()

if(RASTERPROOF_BENCH_TOOLS AND TARGET benchmark::benchmark AND TARGET rasterproof_pipeline)
  add_executable(judge_bench bench/judge_bench.cpp)
  target_link_libraries(judge_bench PRIVATE rasterproof_oracles rasterproof_pipeline
                        benchmark::benchmark rasterproof_warnings)
  target_compile_definitions(judge_bench PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
