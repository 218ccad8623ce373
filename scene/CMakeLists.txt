add_library(rasterproof_scene
  scene.cpp
  camera.cpp
  multisample.cpp
  passes.cpp
  json.cpp
  validate.cpp
  features.cpp
  texture.cpp
  image.cpp
  limits.cpp
)
target_include_directories(rasterproof_scene PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_scene
  PUBLIC nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
  PRIVATE rasterproof_warnings)

# OpenImageIO (and the ~250 libraries it pulls in) lives in a module that scene/image.cpp loads
# when a program first reads or writes an image file, so a process that does not touch image files
# never maps them (docs/decisions.md, "Image I/O in a module loaded on first use"). The module sits
# next to `rasterproof` (build/<preset>/cli/); the programs look there, where an installed
# program finds it (bin/../lib/rasterproof/), in their RUNPATH and then at its build-tree path
# compiled in (scene/image_io_module.hpp).
add_library(rasterproof_image_io MODULE image_io_module.cpp)
target_include_directories(rasterproof_image_io PRIVATE "${CMAKE_SOURCE_DIR}")
target_link_libraries(rasterproof_image_io PRIVATE OpenImageIO::OpenImageIO rasterproof_warnings)
set_target_properties(rasterproof_image_io PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/cli"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
file(RELATIVE_PATH _module_from_bindir "/${CMAKE_INSTALL_BINDIR}" "/${RASTERPROOF_INSTALL_MODULEDIR}")
target_compile_definitions(rasterproof_scene PRIVATE
  RASTERPROOF_IMAGE_IO_MODULE_NAME="$<TARGET_FILE_NAME:rasterproof_image_io>"
  RASTERPROOF_IMAGE_IO_MODULE_FROM_BINDIR="${_module_from_bindir}"
  RASTERPROOF_IMAGE_IO_MODULE_BUILD_PATH="$<TARGET_FILE:rasterproof_image_io>")
# Every program that links the scene library finds the module built.
add_dependencies(rasterproof_scene rasterproof_image_io)

if(BUILD_TESTING)
  add_executable(scene_tests
    tests/json_test.cpp
    tests/validate_test.cpp
    tests/passes_test.cpp
    tests/features_test.cpp
    tests/texture_test.cpp
    tests/image_test.cpp
    tests/roundtrip_property_test.cpp
  )
  target_link_libraries(scene_tests PRIVATE rasterproof_scene rapidcheck GTest::gtest_main
                        rasterproof_warnings)
  target_compile_definitions(scene_tests PRIVATE
    RASTERPROOF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
    RASTERPROOF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  include(GoogleTest)
  gtest_discover_tests(scene_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
