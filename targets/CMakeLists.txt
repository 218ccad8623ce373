# Debian's libshaderc.so leaves glslang and SPIRV-Tools symbols to libraries that are only
# shipped as static archives; libshaderc_combined.a carries all of them.
# Debian's libshaderc.so leaves glslang's and SPIRV-Tools' symbols to libraries Debian ships only
# as static archives, and libshaderc_combined.a carries neither: link shaderc_combined followed
# by glslang's and SPIRV-Tools' own CMake targets (which know their dependencies).
# (glslang's own CMake config cannot be used: it names glslangValidator, which is not installed).
pkg_check_modules(SHADERC_COMBINED IMPORTED_TARGET shaderc_combined)
set(RASTERPROOF_SHADERC_DEPS "")
set(RASTERPROOF_SHADERC_DEPS_FOUND TRUE)
foreach(_lib SPIRV glslang MachineIndependent OSDependent GenericCodeGen OGLCompiler
             glslang-default-resource-limits SPIRV-Tools-opt SPIRV-Tools)
  find_library(RASTERPROOF_LIB_${_lib} NAMES lib${_lib}.a ${_lib})
  if(RASTERPROOF_LIB_${_lib})
    list(APPEND RASTERPROOF_SHADERC_DEPS "${RASTERPROOF_LIB_${_lib}}")
  elseif(NOT _lib STREQUAL "OGLCompiler")
    set(RASTERPROOF_SHADERC_DEPS_FOUND FALSE)
  endif()
endforeach()
if(SHADERC_COMBINED_FOUND AND RASTERPROOF_SHADERC_DEPS_FOUND)
  string(JOIN "," _deps ${RASTERPROOF_SHADERC_DEPS})
  set(RASTERPROOF_SHADERC PkgConfig::SHADERC_COMBINED "$<LINK_GROUP:RESCAN,${_deps}>")
else()
  set(RASTERPROOF_SHADERC PkgConfig::SHADERC)
endif()
find_package(Threads REQUIRED)
# The OpenGL targets: EGL (libegl-dev) and the GL headers (libgl-dev); GL entry points are loaded
# through eglGetProcAddress, so only libEGL is linked.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)

add_library(rasterproof_targets
  target.cpp pass_chain.cpp
  vulkan_target.cpp vulkan_device.cpp vulkan_resources.cpp vulkan_batch.cpp
  shader_source.cpp draw_prep.cpp vulkan_shaders.cpp vulkan_disk_cache.cpp
  gl_context.cpp gl_shaders.cpp gl_target.cpp
  exec_target.cpp
)
target_include_directories(rasterproof_targets PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_targets
  PUBLIC rasterproof_pipeline rasterproof_oracles rasterproof_scene
  PRIVATE Vulkan::Vulkan PkgConfig::EGL ${RASTERPROOF_SHADERC} Threads::Threads nlohmann_json::nlohmann_json rasterproof_warnings)

if(BUILD_TESTING)
  include(GoogleTest)
  # A tiny stand-in for `rasterproof exec-adapter` so the exec tests run before the CLI wires it.
  add_executable(targets_exec_adapter tests/exec_adapter_main.cpp
                 "${CMAKE_SOURCE_DIR}/cli/exec_adapter_cmd.cpp"
                 "${CMAKE_SOURCE_DIR}/cli/targets_cmd.cpp")
  target_link_libraries(targets_exec_adapter PRIVATE rasterproof_targets CLI11::CLI11
                        nlohmann_json::nlohmann_json rasterproof_warnings)
  add_executable(targets_tests
    tests/reference_target_test.cpp
    tests/vulkan_target_test.cpp
    tests/exec_target_test.cpp
  )
  target_link_libraries(targets_tests PRIVATE rasterproof_targets rasterproof_pipeline
                        rasterproof_oracles GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(targets_tests PRIVATE
    RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    RASTERPROOF_EXEC_ADAPTER="$<TARGET_FILE:targets_exec_adapter>")
  add_dependencies(targets_tests targets_exec_adapter)
  # The OpenGL targets' tests: one process each (gtest_discover_tests), so each starts its own
  # driver on EGL's one surfaceless display. Labels "unit;gl".
  add_executable(gl_target_tests tests/gl_target_test.cpp)
  target_link_libraries(gl_target_tests PRIVATE rasterproof_targets rasterproof_pipeline
                        rasterproof_oracles GTest::gtest_main rasterproof_warnings)
  target_compile_definitions(gl_target_tests PRIVATE RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(gl_target_tests DISCOVERY_TIMEOUT 120)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/gl_target_tests_labels.cmake"
    "if(DEFINED gl_target_tests_TESTS)\n"
    "  set_tests_properties(\${gl_target_tests_TESTS} PROPERTIES LABELS \"unit;gl\"\n"
    "                       ENVIRONMENT \"ASAN_OPTIONS=detect_leaks=0\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               "${CMAKE_CURRENT_BINARY_DIR}/gl_target_tests_labels.cmake")
  # Labels "unit;vulkan" (a list cannot pass through gtest_discover_tests' PROPERTIES, so a
  # CTest include file sets them on the discovered tests). lavapipe's LLVM JIT leaks by design
  # under LeakSanitizer; leaks are not what these test, so detect_leaks=0 for them only.
  gtest_discover_tests(targets_tests DISCOVERY_TIMEOUT 120)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/targets_tests_labels.cmake"
    "if(DEFINED targets_tests_TESTS)\n"
    "  set_tests_properties(\${targets_tests_TESTS} PROPERTIES LABELS \"unit;vulkan\"\n"
    "                       ENVIRONMENT \"ASAN_OPTIONS=detect_leaks=0\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               "${CMAKE_CURRENT_BINARY_DIR}/targets_tests_labels.cmake")
endif()

if(RASTERPROOF_BENCH_TOOLS AND TARGET benchmark::benchmark)
  add_executable(vulkan_bench bench/vulkan_bench.cpp)
  target_link_libraries(vulkan_bench PRIVATE rasterproof_targets rasterproof_oracles rasterproof_pipeline rasterproof_generators Vulkan::Vulkan
                        benchmark::benchmark rasterproof_warnings)
endif()
