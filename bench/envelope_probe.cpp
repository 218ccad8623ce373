// Why a pixel's envelope is as wide as it is: `envelope_probe TARGET PROFILE SCENE [X Y | WIDTH]`.
// SCENE is a scene file or `generated:DIST:SEED` (a campaign's case, fuzz/campaign_scene.hpp).
// Renders SCENE on TARGET once and, for pixel (X, Y) (or, without them, ten of the widest
// covered pixels, or with WIDTH ten pixels of that width), prints the target's value, the
// envelope's per-channel hull, its state count and its widest state's width (the width the
// tightness statistic counts), and each fragment that may reach the pixel before any fragment
// operation (oracles/envelope.hpp, SceneOracle::fragment_color and fragment_depth): its draw,
// primitive, coverage verdict and colour / depth intervals with their widths in stored units.
// PROFILE is `target` (the target's
// own), `spec`, `spec+binary32` or `reference`. The widths are those of docs/oracles.md,
// "Envelope width"; this tool only prints them.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/target_args.hpp"
#include "fuzz/campaign_scene.hpp"
#include "oracles/envelope.hpp"
#include "oracles/judge.hpp"
#include "scene/image.hpp"
#include "scene/json.hpp"
#include "targets/target.hpp"

namespace {

using namespace rasterproof;

const char* cover_name(oracles::Cover c) {
  return c == oracles::Cover::must ? "MUST" : c == oracles::Cover::may ? "MAY" : "MUST_NOT";
}

// The widest channel of a colour hull, in stored units.
double width(const std::array<oracles::Iv, 4>& c) {
  double w = 0;
  for (const oracles::Iv& v : c) w = std::max(w, v.hi - v.lo);
  return w;
}

// The widest state's widest channel, in stored units (docs/oracles.md, "Envelope width").
double state_width(const oracles::PixelEnvelope& e) {
  double w = 0;
  for (const oracles::PixelState& st : e.states) w = std::max(w, width(st.color));
  return w;
}

void print_pixel(oracles::SceneOracle& o, const image::Framebuffer& fb, std::int32_t x, std::int32_t y) {
  const oracles::PixelEnvelope e = o.evaluate(x, y);
  const std::vector<oracles::PixelFragment> frags = o.evaluated_fragments();
  const std::size_t i = fb.index(std::uint32_t(x), std::uint32_t(y));
  std::printf("pixel (%d, %d): target [%g %g %g %g], %zu states, hull width %.3f, widest state %.3f\n", x, y,
              image::stored_color(fb, i, 0), image::stored_color(fb, i, 1), image::stored_color(fb, i, 2),
              image::stored_color(fb, i, 3), e.states.size(), width(e.color), state_width(e));
  for (int k = 0; k < 4; ++k) std::printf("  channel %d: [%.4f, %.4f]\n", k, e.color[k].lo, e.color[k].hi);
  for (const oracles::PixelFragment& f : frags) {
    const oracles::Prim& p = o.prims()[std::size_t(f.prim)];
    const std::array<oracles::Iv, 4> c = o.fragment_color(f.prim, x, y);
    const oracles::Iv z = o.fragment_depth(f.prim, x, y);
    std::printf("  draw %d prim %d piece %d %s%s: depth [%.6g, %.6g]%s%s%s clip_shift %.3g px, edge slack %u %u %u\n",
                p.draw, p.prim, p.piece, cover_name(f.cover), f.pair >= 0 ? " (paired)" : "", z.lo, z.hi,
                p.polygon ? " polygon" : "", p.stable ? "" : " unstable", p.wild ? " wild" : "", p.clip_shift,
                unsigned(p.edge_slack[0]), unsigned(p.edge_slack[1]), unsigned(p.edge_slack[2]));
    std::printf("    triangulated %d guard_cut %d cut_index %d cut_shift %.3g px poly_shift %.3g px\n",
                int(p.triangulated), int(p.guard_cut), int(p.cut_index), p.cut_shift, p.poly_shift);
    for (const oracles::ScreenVertex& v : p.v)
      std::printf("    vertex (%.4f, %.4f) +- (%.2g, %.2g) px, 1/w [%.6g, %.6g], colour [%.4f %.4f %.4f %.4f]\n",
                  v.wx.mid(), v.wy.mid(), v.wx.width() / 2, v.wy.width() / 2, v.inv_w.lo, v.inv_w.hi, v.color[0].mid(),
                  v.color[1].mid(), v.color[2].mid(), v.color[3].mid());
    for (int k = 0; k < 4; ++k)
      std::printf("    colour %d: [%.7f, %.7f] width %.3f LSB8\n", k, c[k].lo, c[k].hi, 255 * (c[k].hi - c[k].lo));
    // A textured draw's (s, t) boxes at the sample and its quad's lambda.
    std::array<oracles::TexCoordBox, 6> b;
    const int n = o.tex_coords(f.prim, x, y, false, b);
    for (int k = 0; k < n; ++k)
      std::printf("    texcoord %d: s [%.7g, %.7g] t [%.7g, %.7g]\n", k, b[std::size_t(k)].s.lo, b[std::size_t(k)].s.hi,
                  b[std::size_t(k)].t.lo, b[std::size_t(k)].t.hi);
    if (n > 0) {
      const oracles::Iv l = o.tex_lod(f.prim, x, y);
      std::printf("    lambda [%.5g, %.5g]\n", l.lo, l.hi);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 6 && argc != 5) {
    std::fprintf(stderr, "usage: envelope_probe TARGET PROFILE SCENE [X Y | WIDTH]\n");
    return 2;
  }
  std::unique_ptr<targets::Target> t;
  oracles::PrecisionProfile p;
  if (const int rc = bench::target_and_profile("envelope_probe", argv[1], argv[2], t, p)) return rc;
  const std::string name = argv[3];
  scene::LoadResult lr;
  if (name.rfind("generated:", 0) == 0) {
    const std::size_t a = name.find(':', 10);
    if (a == std::string::npos) {
      std::fprintf(stderr, "envelope_probe: want generated:DIST:SEED\n");
      return 2;
    }
    lr.scene = fuzz::campaign_scene(std::stoull(name.substr(a + 1)), name.substr(10, a - 10));
  } else {
    lr = scene::load_scene_file(name);
  }
  if (!lr.ok()) {
    std::fprintf(stderr, "envelope_probe: %s\n",
                 lr.errors.empty() ? "cannot load the scene" : lr.errors[0].str().c_str());
    return 2;
  }
  const targets::RenderResult rr = t->render(*lr.scene);
  if (!rr.ok()) {
    std::fprintf(stderr, "envelope_probe: the target did not render the scene\n");
    return 3;
  }
  oracles::SceneOracle o(*lr.scene, p);
  if (argc == 6) {
    print_pixel(o, rr.fb, std::stoi(argv[4]), std::stoi(argv[5]));
    return 0;
  }
  struct Wide {
    double w;
    std::int32_t x, y;
  };
  std::vector<Wide> wide;
  for (std::int32_t y = 0; y < std::int32_t(rr.fb.height); ++y)
    for (std::int32_t x = 0; x < std::int32_t(rr.fb.width); ++x) {
      const oracles::PixelEnvelope e = o.evaluate(x, y);
      if (!o.evaluated_fragments().empty()) wide.push_back({state_width(e), x, y});
    }
  std::sort(wide.begin(), wide.end(), [](const Wide& a, const Wide& b) { return a.w > b.w; });
  // WIDTH: pixels of that width (in (WIDTH - 1, WIDTH]) instead of the widest.
  if (argc == 5) {
    const double w = std::stod(argv[4]);
    std::erase_if(wide, [&](const Wide& e) { return !(e.w > w - 1 && e.w <= w); });
  }
  for (std::size_t k = 0; k < wide.size(); k += std::max<std::size_t>(1, wide.size() / 10))
    print_pixel(o, rr.fb, wide[k].x, wide[k].y);
  return 0;
}
