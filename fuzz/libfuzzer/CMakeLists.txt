# The libFuzzer targets (docs/fuzzing.md, "libFuzzer targets"), built only with
# RASTERPROOF_LIBFUZZER=ON (the `fuzz` preset): the project's code is then compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt) and these executables
# link libFuzzer's driver as well.
#   scene_parser_fuzzer   bytes -> scene::parse_scene: never crashes, throws or hangs; what it
#                         accepts validates and round-trips through to_json_string
#   differential_fuzzer   bytes -> a generated scene -> a target -> the oracle: aborts on a
#                         failure no known failure explains
# libFuzzer's flags at link time; a build for OSS-Fuzz or ClusterFuzzLite may pass its
# $LIB_FUZZING_ENGINE here instead.
set(RASTERPROOF_LIBFUZZER_LINK "-fsanitize=fuzzer,address,undefined" CACHE STRING
    "Link flags of the libFuzzer executables")
separate_arguments(_rp_fuzzer_link UNIX_COMMAND "${RASTERPROOF_LIBFUZZER_LINK}")

add_executable(scene_parser_fuzzer scene_parser_fuzzer.cpp)
target_link_libraries(scene_parser_fuzzer PRIVATE rasterproof_scene rasterproof_warnings)
target_link_options(scene_parser_fuzzer PRIVATE ${_rp_fuzzer_link})

# gate::run_scene (gate/run_case.hpp) judges like the gate; gate/ is added after fuzz/, so the
# condition is the one gate/ is built under.
if(TARGET rasterproof_targets AND TARGET rasterproof_known_failures)
  add_executable(differential_fuzzer differential_fuzzer.cpp)
  target_link_libraries(differential_fuzzer PRIVATE rasterproof_gate rasterproof_targets rasterproof_generators
                        rasterproof_scene rasterproof_warnings)
  target_link_options(differential_fuzzer PRIVATE ${_rp_fuzzer_link})
endif()

# Each fuzzer a few seconds on its seed corpus (make_corpus.sh), exit 0 expected.
if(BUILD_TESTING AND TARGET differential_fuzzer)
  add_test(NAME libfuzzer_smoke
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh" "${CMAKE_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/smoke")
  set_tests_properties(libfuzzer_smoke PROPERTIES LABELS fuzz TIMEOUT 300)
endif()
