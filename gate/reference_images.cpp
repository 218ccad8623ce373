#include "gate/reference_images.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "pipeline/render.hpp"
#include "scene/fnv.hpp"
#include "scene/json.hpp"

namespace rasterproof::gate {

namespace fs = std::filesystem;

namespace {

fs::path digests_file(const Suite& s) { return s.root / "reference" / "digests.txt"; }
fs::path png_of(const Suite& s, const std::string& name) { return s.root / "reference" / (name + ".png"); }

std::map<std::string, std::string> read_digests(const fs::path& file) {
  std::map<std::string, std::string> m;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string digest, name;
    if (ls >> digest >> name) m[name] = digest;
  }
  return m;
}

// Pixels whose 8-bit colour in `fb` differs from the PNG at `png`; -1 when it cannot be read
// or has another size.
long long pixels_differ(const image::Framebuffer& fb, const fs::path& png) {
  std::error_code ec;
  if (!fs::is_regular_file(png, ec)) return -1;
  try {
    const image::RgbaImage old = image::read_rgba(png);
    if (old.width != fb.width || old.height != fb.height) return -1;
    long long n = 0;
    for (std::uint32_t y = 0; y < fb.height; ++y)
      for (std::uint32_t x = 0; x < fb.width; ++x) {
        const scene::Vec4 c = fb.color(x, y);
        const std::size_t i = (std::size_t(y) * fb.width + x) * 4;
        for (int k = 0; k < 4; ++k)
          if (image::float_to_unorm(c[k], 8) != image::float_to_unorm(old.rgba[i + k], 8)) {
            ++n;
            break;
          }
      }
    return n;
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace

std::uint64_t framebuffer_digest(const image::Framebuffer& fb) {
  Fnv1a f;
  f.value(fb.width);
  f.value(fb.height);
  f.value(static_cast<int>(fb.color_format));
  f.value(static_cast<int>(fb.depth_format));
  f.value(fb.has_stencil);
  f.bytes(fb.color8.data(), fb.color8.size());
  f.bytes(fb.color32f.data(), fb.color32f.size() * sizeof(float));
  f.bytes(fb.depth.data(), fb.depth.size() * sizeof(std::uint32_t));
  f.bytes(fb.stencil.data(), fb.stencil.size());
  return f.h;
}

ReferenceImagesReport compare_reference_images(const Suite& suite, bool write, const pipeline::FaultSet& inject) {
  ReferenceImagesReport rep;
  const std::map<std::string, std::string> old = read_digests(digests_file(suite));
  std::map<std::string, std::string> now;
  pipeline::RenderOptions opt;
  opt.faults = inject;
  for (const SuiteCase& c : suite.cases) {
    ++rep.scenes;
    const scene::LoadResult lr = scene::load_scene_file(c.path);
    if (!lr.ok()) {
      rep.errors.push_back(c.path.string() + ": " + lr.errors.front().str());
      continue;
    }
    image::Framebuffer fb;
    try {
      fb = pipeline::render(*lr.scene, opt);
    } catch (const std::exception& e) {
      rep.errors.push_back(c.path.string() + ": the reference cannot render it: " + e.what());
      continue;
    }
    const std::string d = hex_digest(framebuffer_digest(fb));
    now[c.name] = d;
    const auto it = old.find(c.name);
    if (it == old.end()) {
      rep.changes.push_back({ImageChange::Kind::added, c.name, "", d, -1});
    } else if (it->second != d) {
      rep.changes.push_back(
          {ImageChange::Kind::changed, c.name, it->second, d, pixels_differ(fb, png_of(suite, c.name))});
    }
    std::error_code ec;
    if (write && (it == old.end() || it->second != d || !fs::exists(png_of(suite, c.name), ec))) {
      fs::create_directories(png_of(suite, c.name).parent_path());
      image::write_color(fb, png_of(suite, c.name));
    }
  }
  for (const auto& [name, d] : old)
    if (!now.count(name)) rep.changes.push_back({ImageChange::Kind::removed, name, d, "", -1});
  if (write && rep.errors.empty()) {
    for (const ImageChange& ch : rep.changes) {
      std::error_code ec;
      if (ch.kind == ImageChange::Kind::removed) fs::remove(png_of(suite, ch.name), ec);
    }
    fs::create_directories(digests_file(suite).parent_path());
    std::ofstream out(digests_file(suite));
    out << "# Digests of the reference pipeline's rendering of every scene (rasterproof goldens update).\n";
    for (const auto& [name, d] : now) out << d << " " << name << "\n";
  }
  return rep;
}

}  // namespace rasterproof::gate
