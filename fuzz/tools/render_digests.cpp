// Debugging aid: the reference render's digest of generated scenes, one `SEED DIGEST` a line, to
// compare two builds of the pipeline (a change meant to keep every image bit for bit).
// Usage: render_digests DIST FIRST_SEED COUNT   (DIST: sound or a distribution's name)
// The digest is FNV-1a (64 bits) over the planes (colour, depth, stencil) and their sizes; a
// scene the reference refuses prints its error's first word instead.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "fuzz/campaign_scene.hpp"
#include "pipeline/render.hpp"
#include "scene/fnv.hpp"

namespace {

// A framebuffer plane's length and bytes into the digest.
template <class V>
void plane(rasterproof::Fnv1a& f, const V& v) {
  const std::uint64_t n = v.size();
  f.bytes(&n, sizeof n);
  if (n) f.bytes(v.data(), n * sizeof(v[0]));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s DIST FIRST_SEED COUNT\n", argv[0]);
    return 2;
  }
  const std::string dist = argv[1];
  const std::uint64_t first = std::strtoull(argv[2], nullptr, 10), count = std::strtoull(argv[3], nullptr, 10);
  rasterproof::pipeline::RenderOptions opt;
  opt.threads = 1;
  for (std::uint64_t seed = first; seed < first + count; ++seed) {
    try {
      const rasterproof::scene::Scene s = rasterproof::fuzz::campaign_scene(seed, dist);
      const rasterproof::image::Framebuffer fb = rasterproof::pipeline::render(s, opt);
      rasterproof::Fnv1a f;
      f.bytes(&fb.width, sizeof fb.width);
      f.bytes(&fb.height, sizeof fb.height);
      plane(f, fb.color8);
      plane(f, fb.color32f);
      plane(f, fb.depth);
      plane(f, fb.stencil);
      std::printf("%llu %016llx\n", static_cast<unsigned long long>(seed), static_cast<unsigned long long>(f.h));
    } catch (const std::exception& e) {
      const std::string what = e.what();
      std::printf("%llu error:%s\n", static_cast<unsigned long long>(seed), what.substr(0, what.find(' ')).c_str());
    }
  }
  return 0;
}
