cmake_minimum_required(VERSION 3.25)
project(rasterproof VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RASTERPROOF_WERROR "Treat warnings as errors (CI)" OFF)
option(RASTERPROOF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_library(rasterproof_warnings INTERFACE)
target_compile_options(rasterproof_warnings INTERFACE -Wall -Wextra)
if(RASTERPROOF_WERROR)
  target_compile_options(rasterproof_warnings INTERFACE -Werror)
endif()
if(RASTERPROOF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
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

add_subdirectory(scene)
if(EXISTS "${CMAKE_SOURCE_DIR}/pipeline/CMakeLists.txt")
  add_subdirectory(pipeline)
endif()
add_subdirectory(cli)
