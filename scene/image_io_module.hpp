// The image I/O module's interface: the C functions through which scene/image.cpp reaches
// OpenImageIO (docs/decisions.md, "Image I/O in a module loaded on first use").
//
// Implements: the table of functions the module librasterproof_image_io.so exports through
// rasterproof_image_io_v1() (scene/image_io_module.cpp): write a whole image, open an image and
// report its header (width, height, channels) before any pixel is decoded, read all its pixels
// as 8-bit or float channels, close it. Errors are full sentences naming the file, passed to a
// callback; no C++ object crosses the boundary.
// How the module is found and loaded: image_io() below (scene/image.cpp).
//
// Does not implement: the checks on files and sizes, the conversions between planes
// (scene/image.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

extern "C" {

// Bumped whenever the table below changes; the loader refuses a module of another version.
#define RASTERPROOF_IMAGE_IO_ABI 1u

enum RpPixelType : int { rp_pixel_uint8 = 0, rp_pixel_float = 1 };
// Receives an error message (UTF-8, NUL-terminated) of a call that failed.
typedef void (*RpImageError)(void* ctx, const char* message);
struct RpImageInput;  // an open image file, opaque

struct RpImageIo {
  std::uint32_t abi;  // RASTERPROOF_IMAGE_IO_ABI
  // Writes a w x h image of `channels` interleaved channels of `type`, colour and alpha kept
  // unassociated; the format follows the path's extension. 0 on success.
  int (*write)(const char* path, int w, int h, int channels, int type, const void* data, RpImageError err, void* ctx);
  // Opens an image (alpha kept unassociated) and reports its header; nullptr on failure.
  RpImageInput* (*open)(const char* path, int* w, int* h, int* channels, RpImageError err, void* ctx);
  // Reads every pixel of subimage 0, mip level 0, channels [0, channels), as `type`. 0 on success.
  int (*read)(RpImageInput* in, int channels, int type, void* data, RpImageError err, void* ctx);
  void (*close)(RpImageInput* in);
};

// The module's one exported symbol.
typedef const RpImageIo* (*RpImageIoEntry)(void);
#define RASTERPROOF_IMAGE_IO_ENTRY "rasterproof_image_io_v1"
}

namespace rasterproof::image {

// Where the module was looked for, and the loaded table (nullptr and `error` set when none of
// the places held a loadable module of this ABI). Loaded once, on the first call, and kept:
//   1. $RASTERPROOF_IMAGE_IO_MODULE when set (and then only there);
//   2. librasterproof_image_io.so next to the running executable (/proc/self/exe);
//   3. where `cmake --install` puts it relative to the program's folder, bin/../lib/rasterproof/
//      (the installed `rasterproof`);
//   4. librasterproof_image_io.so by name, where the dynamic loader looks: the program's
//      RUNPATH (the programs that link the installed package have the package's module folder
//      there), LD_LIBRARY_PATH, the loader's cache;
//   5. the module's path in the build tree, compiled in.
struct ImageIoModule {
  const RpImageIo* io = nullptr;
  std::string path;                // the file loaded (for 4., the file the loader found)
  std::vector<std::string> tried;  // every path tried, in order
  std::string error;               // why none loaded: each path with the loader's reason
};
const ImageIoModule& image_io_module();

}  // namespace rasterproof::image
