# The installed package (docs/in-process.md): `cmake --install BUILD [--prefix DIR]` puts
#   include/rasterproof/      the libraries' headers, included as in the source tree
#                             ("targets/target.hpp", "gate/gate.hpp");
#   lib/                      the static libraries, and lib/cmake/rasterproof/ the CMake package
#                             (find_package(rasterproof): targets rasterproof::scene, ::pipeline,
#                             ::oracles, ::targets, ::gate, ..., ::rasterproof (all of them) and
#                             ::cli (the command));
#   lib/rasterproof/          the image I/O module (scene/image_io_module.hpp);
#   bin/rasterproof           the command, which finds the module at ../lib/rasterproof/;
#   share/rasterproof/goldens the golden scenes, baselines and reference images.
# The package is relocatable: every path in it is relative to the prefix it is installed to.
# Included by the top-level CMakeLists.txt after every library is defined.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(RASTERPROOF_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/rasterproof")
# RASTERPROOF_INSTALL_MODULEDIR: the top-level CMakeLists.txt (scene/ compiles it in).
set(RASTERPROOF_INSTALL_GOLDENSDIR "${CMAKE_INSTALL_DATADIR}/rasterproof/goldens")

# `target` exported as rasterproof::`name`, with the same alias in the build tree. Its headers'
# root is the source folder in the build tree and include/rasterproof where installed. The
# warning flags are this build's own: a static library's private link to them
# ($<LINK_ONLY:rasterproof_warnings>) is kept out of its installed interface.
function(rasterproof_export_library target name)
  add_library(rasterproof::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${name}
    INTERFACE_INCLUDE_DIRECTORIES
      "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rasterproof>")
  get_target_property(_libs ${target} INTERFACE_LINK_LIBRARIES)
  if(_libs)
    list(REMOVE_ITEM _libs "$<LINK_ONLY:rasterproof_warnings>")
    set_target_properties(${target} PROPERTIES INTERFACE_LINK_LIBRARIES "${_libs}")
  endif()
  set_property(GLOBAL APPEND PROPERTY RASTERPROOF_EXPORTED ${target})
endfunction()

rasterproof_export_library(rasterproof_scene scene)
rasterproof_export_library(rasterproof_pipeline pipeline)
rasterproof_export_library(rasterproof_oracles_exact oracles_exact)
rasterproof_export_library(rasterproof_oracles oracles)
rasterproof_export_library(rasterproof_targets targets)
rasterproof_export_library(rasterproof_generators generators)
rasterproof_export_library(rasterproof_reduce reduce)
rasterproof_export_library(rasterproof_known_failures known_failures)
rasterproof_export_library(rasterproof_reports reports)
rasterproof_export_library(rasterproof_report_html report_html)
rasterproof_export_library(rasterproof_case_artifacts case_artifacts)
rasterproof_export_library(rasterproof_gate gate)

# rasterproof::rasterproof: every library above (the gate links all of them).
add_library(rasterproof_toolkit INTERFACE)
target_link_libraries(rasterproof_toolkit INTERFACE rasterproof_gate)
rasterproof_export_library(rasterproof_toolkit rasterproof)

get_property(_exported GLOBAL PROPERTY RASTERPROOF_EXPORTED)
install(TARGETS ${_exported} EXPORT rasterproof-targets
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")

# The command, exported as rasterproof::cli; it finds the module at its path relative to the
# command's folder (scene/image_io_module.hpp, step 3). No RUNPATH: the build tree's copy would
# carry CMake's padding for it, empty entries that the dynamic loader reads as the current folder.
set_target_properties(rasterproof PROPERTIES EXPORT_NAME cli)
install(TARGETS rasterproof EXPORT rasterproof-targets RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(TARGETS rasterproof_image_io LIBRARY DESTINATION "${RASTERPROOF_INSTALL_MODULEDIR}")

# The headers of the exported libraries, in the source tree's layout.
install(DIRECTORY scene pipeline oracles targets gate reports fuzz
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/rasterproof"
  FILES_MATCHING PATTERN "*.hpp" PATTERN "*.inc"
  PATTERN tests EXCLUDE PATTERN bench EXCLUDE PATTERN libfuzzer EXCLUDE PATTERN tools EXCLUDE
  PATTERN assets EXCLUDE)

install(DIRECTORY goldens/ DESTINATION "${RASTERPROOF_INSTALL_GOLDENSDIR}"
  PATTERN tests EXCLUDE PATTERN CMakeLists.txt EXCLUDE)

# The shaderc library the Vulkan target links (targets/CMakeLists.txt), found again by the
# package through pkg-config.
get_target_property(_targets_libs rasterproof_targets INTERFACE_LINK_LIBRARIES)
if("${_targets_libs}" MATCHES "PkgConfig::SHADERC_COMBINED")
  set(RASTERPROOF_SHADERC_PREFIX SHADERC_COMBINED)
  set(RASTERPROOF_SHADERC_MODULE shaderc_combined)
else()
  set(RASTERPROOF_SHADERC_PREFIX SHADERC)
  set(RASTERPROOF_SHADERC_MODULE shaderc)
endif()

install(EXPORT rasterproof-targets NAMESPACE rasterproof:: DESTINATION "${RASTERPROOF_INSTALL_CMAKEDIR}")
configure_package_config_file(cmake/rasterproof-config.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/rasterproof-config.cmake"
  INSTALL_DESTINATION "${RASTERPROOF_INSTALL_CMAKEDIR}"
  PATH_VARS RASTERPROOF_INSTALL_MODULEDIR RASTERPROOF_INSTALL_GOLDENSDIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/rasterproof-config-version.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/rasterproof-config.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/rasterproof-config-version.cmake"
  DESTINATION "${RASTERPROOF_INSTALL_CMAKEDIR}")

# The package as a rasterizer's project uses it: installed to a fresh prefix, the example built
# against that prefix alone and run on the installed goldens (examples/tests/inprocess_target_test.sh).
# Not under the sanitizers: their libraries would need the example built with them too.
if(BUILD_TESTING AND NOT RASTERPROOF_SANITIZE AND NOT RASTERPROOF_LIBFUZZER)
  add_test(NAME installed_package_tests
    COMMAND bash "${PROJECT_SOURCE_DIR}/examples/tests/inprocess_target_test.sh" "${CMAKE_COMMAND}"
            "${CMAKE_MAKE_PROGRAM}" "${CMAKE_CXX_COMPILER}" "${CMAKE_BINARY_DIR}" "${PROJECT_SOURCE_DIR}"
            "${CMAKE_BINARY_DIR}/installed-package-test")
  set_tests_properties(installed_package_tests PROPERTIES LABELS "cli;package" TIMEOUT 300)
endif()
