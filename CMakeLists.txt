cmake_minimum_required(VERSION 3.25)
project(rasterproof VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RASTERPROOF_WERROR "Treat warnings as errors (CI)" OFF)
option(RASTERPROOF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RASTERPROOF_LIBFUZZER "Build the libFuzzer targets (clang only; fuzz/libfuzzer/, docs/fuzzing.md)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_library(rasterproof_warnings INTERFACE)
target_compile_options(rasterproof_warnings INTERFACE -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict inside libstdc++'s std::string assignment at -O3, a known false
  # positive (GCC bug 105329); it is not about our code.
  target_compile_options(rasterproof_warnings INTERFACE -Wno-restrict)
endif()
if(RASTERPROOF_WERROR)
  target_compile_options(rasterproof_warnings INTERFACE -Werror)
endif()
if(RASTERPROOF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RASTERPROOF_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RASTERPROOF_LIBFUZZER needs clang (libFuzzer); use the `fuzz` preset")
  endif()
  # All project code carries libFuzzer's coverage instrumentation and the sanitizers; only the
  # fuzzer executables link libFuzzer itself (fuzz/libfuzzer/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The measuring programs (Google Benchmark runners, the bench/ tools) are not built under the
# sanitizers: no test runs them, and timings under ASan mean nothing.
if(RASTERPROOF_SANITIZE)
  set(RASTERPROOF_BENCH_TOOLS OFF)
else()
  set(RASTERPROOF_BENCH_TOOLS ON)
endif()

include(CTest)  # before any package config can touch BUILD_TESTING
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config names /usr/include/opencv4 even when OpenCV's headers are not
# installed; CMake rejects missing include paths, so keep only the ones that exist.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    set(_kept "")
    foreach(_d IN LISTS _dirs)
      if(EXISTS "${_d}")
        list(APPEND _kept "${_d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_kept}")
  endif()
endforeach()
find_package(glm REQUIRED)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
find_package(Vulkan REQUIRED)
find_package(benchmark REQUIRED)
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SHADERC REQUIRED IMPORTED_TARGET shaderc)


# Build-tree facts compiled into the programs.
set(RASTERPROOF_SOURCE_DIR "${CMAKE_SOURCE_DIR}")
# Where `cmake --install` puts the image I/O module (cmake/package.cmake); the programs look for
# it there relative to their own folder (scene/image_io_module.hpp).
include(GNUInstallDirs)
set(RASTERPROOF_INSTALL_MODULEDIR "${CMAKE_INSTALL_LIBDIR}/rasterproof")

add_subdirectory(scene)
if(EXISTS "${CMAKE_SOURCE_DIR}/pipeline/CMakeLists.txt")
  add_subdirectory(pipeline)
endif()
if(EXISTS "${CMAKE_SOURCE_DIR}/oracles/CMakeLists.txt")
  add_subdirectory(oracles)
endif()
if(EXISTS "${CMAKE_SOURCE_DIR}/targets/CMakeLists.txt")
  add_subdirectory(targets)
endif()
if(EXISTS "${CMAKE_SOURCE_DIR}/fuzz/CMakeLists.txt")
  add_subdirectory(fuzz)
endif()
if(EXISTS "${CMAKE_SOURCE_DIR}/properties/CMakeLists.txt" AND TARGET rasterproof_targets)
  add_subdirectory(properties)
endif()
add_subdirectory(reports)
if(TARGET rasterproof_targets)
  add_subdirectory(gate)
endif()
if(EXISTS "${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
add_subdirectory(goldens)
add_subdirectory(cli)

# The installed CMake package (find_package(rasterproof), docs/in-process.md).
if(TARGET rasterproof_gate)
  include(cmake/package.cmake)
endif()

# The sources follow .clang-format (scripts/check-format.sh; clang-format-14 from scripts/setup.sh).
# Once per suite run: not under the sanitizer build, which checks the same sources again.
if(BUILD_TESTING AND NOT RASTERPROOF_SANITIZE)
  add_test(NAME format_tests COMMAND bash "${CMAKE_SOURCE_DIR}/scripts/check-format.sh")
  set_tests_properties(format_tests PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()
