// The image I/O module librasterproof_image_io.so: OpenImageIO behind the C table of
// scene/image_io_module.hpp. The only code of the project that links OpenImageIO; the programs
// load it when they first read or write an image file (scene/image.cpp).
#include <OpenImageIO/imageio.h>

#include <memory>
#include <string>
#include <utility>

#include "scene/image_io_module.hpp"

// An open image file and its name (for the messages).
struct RpImageInput {
  std::unique_ptr<OIIO::ImageInput> in;
  std::string path;
};

namespace {

OIIO::TypeDesc type_of(int t) { return t == rp_pixel_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8; }

int fail(RpImageError err, void* ctx, const std::string& message) {
  err(ctx, message.c_str());
  return 1;
}

int write_image(const char* path, int w, int h, int channels, int type, const void* data, RpImageError err, void* ctx) {
  const std::string p = path;
  auto out = OIIO::ImageOutput::create(p);
  if (!out) return fail(err, ctx, p + ": cannot write: " + OIIO::geterror());
  OIIO::ImageSpec spec(w, h, channels, type_of(type));
  // Colour and alpha are independent values here, never premultiplied.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(p, spec)) return fail(err, ctx, p + ": cannot open for writing: " + out->geterror());
  if (!out->write_image(type_of(type), data)) return fail(err, ctx, p + ": write failed: " + out->geterror());
  if (!out->close()) return fail(err, ctx, p + ": close failed: " + out->geterror());
  return 0;
}

RpImageInput* open_image(const char* path, int* w, int* h, int* channels, RpImageError err, void* ctx) {
  const std::string p = path;
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // keep alpha unassociated (no premultiply)
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(p, &config);
  if (!in) {
    fail(err, ctx, p + ": cannot read image: " + OIIO::geterror());
    return nullptr;
  }
  *w = in->spec().width;
  *h = in->spec().height;
  *channels = in->spec().nchannels;
  return new RpImageInput{std::move(in), p};
}

int read_image(RpImageInput* f, int channels, int type, void* data, RpImageError err, void* ctx) {
  if (!f->in->read_image(0, 0, 0, channels, type_of(type), data))
    return fail(err, ctx, f->path + ": read failed: " + f->in->geterror());
  return 0;
}

void close_image(RpImageInput* f) {
  f->in->close();
  delete f;
}

constexpr RpImageIo kTable{RASTERPROOF_IMAGE_IO_ABI, write_image, open_image, read_image, close_image};

}  // namespace

extern "C" __attribute__((visibility("default"))) const RpImageIo* rasterproof_image_io_v1() { return &kTable; }
