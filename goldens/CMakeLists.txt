# The goldens as CI runs them (docs/gate.md): the gate over every golden against the reference
# and against lavapipe with its baseline, the reference images unchanged, and every catalogue
# fault failing at least one golden.
if(BUILD_TESTING AND TARGET rasterproof_gate)
  set(_rp "$<TARGET_FILE:rasterproof>")
  set(_out "${CMAKE_BINARY_DIR}/goldens")
  add_test(NAME goldens_gate_reference
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_goldens.sh" ${_rp} "${CMAKE_SOURCE_DIR}" reference "${_out}/reference")
  add_test(NAME goldens_gate_lavapipe
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_goldens.sh" ${_rp} "${CMAKE_SOURCE_DIR}" vulkan "${_out}/lavapipe"
            goldens/baselines/lavapipe-22.3.6.csv)
  # The OpenGL drivers (docs/targets.md "gl"), each with its baseline; about 3 s (softpipe), 17 s
  # (llvmpipe) and 25 s (zink) with 2 jobs, most of it one anisotropic scene
  # (regressions/lavapipe-fixed/lavapipe-anisotropic-constant-texture).
  # Under the sanitizers llvmpipe only: softpipe and zink drive the same target code (targets/
  # gl_target.cpp) through other drivers, which the release suite gates.
  set(_gl_drivers llvmpipe softpipe zink)
  if(RASTERPROOF_SANITIZE)
    set(_gl_drivers llvmpipe)
  endif()
  foreach(_drv IN LISTS _gl_drivers)
    set(_extra "")
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/baselines/gl-${_drv}-22.3.6-flakes.txt")
      set(_extra goldens/baselines/gl-${_drv}-22.3.6-flakes.txt)
    endif()
    add_test(NAME goldens_gate_gl_${_drv}
      COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_goldens.sh" ${_rp} "${CMAKE_SOURCE_DIR}" gl:${_drv}
              "${_out}/gl-${_drv}" goldens/baselines/gl-${_drv}-22.3.6.csv ${_extra})
    set_tests_properties(goldens_gate_gl_${_drv} PROPERTIES LABELS "golden;cli;gl" TIMEOUT 600 SKIP_RETURN_CODE 77)
  endforeach()
  add_test(NAME goldens_reference_images COMMAND ${_rp} goldens check --suite "${CMAKE_SOURCE_DIR}/goldens")
  # 30 gate runs: a property of the goldens and the catalogue, not of memory safety (the
  # sanitizer build runs the same code paths in goldens_gate_reference), so not under ASan.
  if(NOT RASTERPROOF_SANITIZE)
    add_test(NAME goldens_faults_fail_goldens
      COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/faults_fail_goldens.sh" ${_rp} "${CMAKE_SOURCE_DIR}" "${_out}/faults")
    set_tests_properties(goldens_faults_fail_goldens PROPERTIES LABELS "golden;cli" TIMEOUT 1200)
  endif()
  add_test(NAME goldens_cover_features
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/goldens_cover_features.sh" ${_rp} "${CMAKE_SOURCE_DIR}")
  set_tests_properties(goldens_gate_reference goldens_reference_images goldens_cover_features
    PROPERTIES LABELS "golden;cli" TIMEOUT 1200)
  set_tests_properties(goldens_gate_lavapipe PROPERTIES LABELS "golden;cli;vulkan" TIMEOUT 1200 SKIP_RETURN_CODE 77)
  # The hard cases (goldens/hard, docs/gate.md "The hard cases"): the corpus gated on the reference
  # and on lavapipe, each scene's status checked against its manifest's `expect`, and what the
  # oracle must conclude on each (goldens_hard_expectations).
  add_test(NAME goldens_hard_gate_reference
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_hard.sh" ${_rp} "${CMAKE_SOURCE_DIR}" reference "${_out}/hard-reference")
  add_test(NAME goldens_hard_gate_lavapipe
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/tests/gate_hard.sh" ${_rp} "${CMAKE_SOURCE_DIR}" vulkan "${_out}/hard-lavapipe")
  set_tests_properties(goldens_hard_gate_reference PROPERTIES LABELS "golden;cli" TIMEOUT 300)
  set_tests_properties(goldens_hard_gate_lavapipe PROPERTIES LABELS "golden;cli;vulkan" TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

if(BUILD_TESTING AND TARGET rasterproof_oracles AND TARGET rasterproof_pipeline)
  add_executable(hard_corpus_tests tests/hard_corpus_test.cpp)
  target_link_libraries(hard_corpus_tests PRIVATE rasterproof_oracles rasterproof_oracles_exact
                        GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(hard_corpus_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME goldens_hard_expectations COMMAND hard_corpus_tests)
  set_tests_properties(goldens_hard_expectations PROPERTIES LABELS "golden;unit" TIMEOUT 300)
endif()
