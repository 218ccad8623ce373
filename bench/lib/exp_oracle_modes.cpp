// The oracle's modes on hard cases: double-only, filtered (with its exact fallback) and exact
// coverage decisions, their time and the wrong verdicts of the double-only one.
//
// For every (triangle, pixel centre) pair of the scenes' triangles under the spec profile, the
// coverage verdict (must / may / must not, oracles/geometry.hpp) three ways:
// - exact: every candidate corner's edge function in integers (classify_exact), the truth;
// - filtered: the oracle's interval filter, the exact corners only where it cannot decide
//   (EdgeFilter::sample_exact) -- what the judge runs;
// - double-only: the same corner evaluation in binary64 with no error bound and no fallback
//   (classify_binary64), a plain floating-point oracle.
// A double-only verdict stricter than the exact one (must or must not where the exact says may,
// or the opposite certainty) would raise a false alarm on a conformant device; a looser one
// (may where the exact is certain) misses a defect. The filtered verdict must equal the exact
// one everywhere (the section reports any difference). Scenes: the hard corpus
// (goldens/hard) where present, a group per family, and generated scenes of the distributions that stress
// coverage (fuzz/generators/scene_gen.hpp).
#include <cmath>
#include <map>
#include <random>

#include "bench/lib/experiments.hpp"
#include "bench/lib/goldens.hpp"
#include "fuzz/generators/scene_gen.hpp"
#include "oracles/geometry.hpp"
#include "oracles/profile.hpp"

namespace rasterproof::bench {

namespace {

using oracles::Cover;

struct Sample {
  std::uint32_t prim;
  std::int64_t X, Y;
};

struct Group {
  oracles::PrecisionProfile profile = oracles::spec_profile();
  std::size_t scenes = 0;
  std::vector<oracles::Prim> prims;
  std::vector<Sample> samples;
};

constexpr std::size_t kMaxSamplesPerScene = 1 << 16;

// The stable, modelled triangles of `s` and their pixel centres (bounding box ∩ framebuffer).
void add_scene(Group& g, const scene::Scene& s, const oracles::PrecisionProfile& p) {
  oracles::CoverageStats stats;
  std::vector<oracles::DrawGeometry> geo;
  try {
    geo = oracles::build_geometry(s, p, stats);
  } catch (const std::exception&) {
    return;
  }
  ++g.scenes;
  const std::int64_t S = std::int64_t(1) << p.subpixel_bits;
  const oracles::PixelBox fb{0, 0, std::int32_t(s.framebuffer.width), std::int32_t(s.framebuffer.height)};
  std::size_t n = 0;
  for (const auto& d : geo)
    for (const auto& t : d.prims) {
      if (t.kind != oracles::PrimKind::triangle || !t.stable || t.wild || n >= kMaxSamplesPerScene) continue;
      const oracles::PixelBox b = t.bbox.meet(fb);
      const auto idx = std::uint32_t(g.prims.size());
      g.prims.push_back(t);
      for (std::int32_t y = b.y0; y < b.y1 && n < kMaxSamplesPerScene; ++y)
        for (std::int32_t x = b.x0; x < b.x1 && n < kMaxSamplesPerScene; ++x, ++n)
          g.samples.push_back({idx, x * S + S / 2, y * S + S / 2});
    }
}

struct Outcome {
  double exact_ns = 0, filtered_ns = 0, double_ns = 0, fallback_share = 0;
  std::uint64_t stricter = 0, looser = 0, filtered_wrong = 0;
};

Outcome measure(const Group& g, const oracles::PrecisionProfile& p, const Budget& b) {
  Outcome o;
  std::vector<Cover> exact(g.samples.size()), filtered(g.samples.size()), dbl(g.samples.size());
  std::vector<oracles::EdgeFilter> filters;
  for (const auto& t : g.prims) filters.push_back(oracles::EdgeFilter::of(t));
  std::uint64_t fallbacks = 0;
  const double n = double(std::max<std::size_t>(1, g.samples.size()));
  o.exact_ns = 1e6 / n *
               median_ms(
                   [&] {
                     for (std::size_t i = 0; i < g.samples.size(); ++i) {
                       const Sample& q = g.samples[i];
                       exact[i] = oracles::classify_exact(g.prims[q.prim], q.X, q.Y, p).cover;
                     }
                   },
                   b);
  o.filtered_ns = 1e6 / n *
                  median_ms(
                      [&] {
                        fallbacks = 0;
                        for (std::size_t i = 0; i < g.samples.size(); ++i) {
                          const Sample& q = g.samples[i];
                          bool ex = false;
                          filtered[i] = filters[q.prim].sample_exact(g.prims[q.prim], q.X, q.Y, p, ex);
                          fallbacks += ex;
                        }
                      },
                      b);
  o.double_ns = 1e6 / n *
                median_ms(
                    [&] {
                      for (std::size_t i = 0; i < g.samples.size(); ++i) {
                        const Sample& q = g.samples[i];
                        dbl[i] = oracles::classify_binary64(g.prims[q.prim], q.X, q.Y, p).cover;
                      }
                    },
                    b);
  o.fallback_share = double(fallbacks) / n;
  for (std::size_t i = 0; i < g.samples.size(); ++i) {
    o.filtered_wrong += filtered[i] != exact[i];
    if (dbl[i] == exact[i]) continue;
    (dbl[i] == Cover::may ? o.looser : o.stricter) += 1;
  }
  return o;
}

// Extended Euclid: x, y with a x + b y = gcd(a, b).
std::int64_t ext_gcd(std::int64_t a, std::int64_t b, std::int64_t& x, std::int64_t& y) {
  if (b == 0) return x = 1, y = 0, a;
  std::int64_t x1 = 0, y1 = 0;
  const std::int64_t g = ext_gcd(b, a % b, x1, y1);
  x = y1, y = x1 - (a / b) * y1;
  return g;
}

// Triangles with an edge a -> b as near a pixel centre C as integers allow without touching it:
// E(C) = dx (Cy - ay) - dy (Cx - ax) = +-1 (in subpixels^2) with a = C - (u, v), (dx, dy)
// from dx v - dy u = 1 (extended Euclid), u, v, dx, dy between 2^26 and 2^27 subpixels, so
// the vertices lie up to 2^20 px away (inside the guard band's reach at a 64 px viewport).
// Built directly at window positions on the subpixel grid (oracles::screen_vertex), as the
// judge receives vertices after the division by w and clipping. E's products carry 54 bits:
// binary64 rounds them, an integer evaluation does not. The samples: C and its 8 neighbours.
void add_near_edges(Group& g, int count) {
  g.profile = oracles::reference_profile();
  const oracles::PrecisionProfile& p = g.profile;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> big(std::int64_t(1) << 26, std::int64_t(1) << 27), pix(4, 59);
  const std::int64_t S = std::int64_t(1) << p.subpixel_bits;
  const double inv = 1.0 / double(S);
  oracles::CoverageStats stats;
  const auto at = [&](std::int64_t X, std::int64_t Y) {
    return oracles::screen_vertex(double(X) * inv, double(Y) * inv, 0.5, p, stats);
  };
  for (int made = 0; made < count;) {
    const std::int64_t cx = pix(rng) * S + S / 2, cy = pix(rng) * S + S / 2, u = big(rng), v = big(rng);
    std::int64_t x = 0, y = 0;
    if (ext_gcd(v, u, x, y) != 1) continue;  // v x + u y = 1: dx = x, dy = -y
    std::int64_t dx = x, dy = -y;
    const std::int64_t k = (big(rng) - dx) / u;  // dx + k u, dy + k v keep dx v - dy u = 1
    dx += k * u, dy += k * v;
    const std::int64_t ax = cx - u, ay = cy - v, bx = ax + dx, by = ay + dy;
    // The third vertex far on one side of the edge, so that C lies inside or outside by E = +-1.
    const bool flip = rng() & 1;
    const std::array<oracles::ScreenVertex, 3> tri = {at(ax, ay), at(bx, by),
                                                      at(cx + (flip ? dy : -dy) / 2, cy + (flip ? -dx : dx) / 2)};
    const oracles::Prim t = oracles::make_triangle(tri, p.subpixel_bits);
    if (!t.stable || t.wild) continue;
    const auto idx = std::uint32_t(g.prims.size());
    g.prims.push_back(t);
    for (std::int64_t oy = -1; oy <= 1; ++oy)
      for (std::int64_t ox = -1; ox <= 1; ++ox) g.samples.push_back({idx, cx + ox * S, cy + oy * S});
    ++made;
  }
  ++g.scenes;
}

}  // namespace

Section oracle_modes(const Options& o) {
  const oracles::PrecisionProfile p = oracles::spec_profile();
  std::map<std::string, Group> groups;
  std::vector<GoldenScene> hard;
  std::string why;  // no hard corpus: the other groups only
  const auto families = hard_families(o.goldens);
  if (golden_scenes(o.goldens + "/hard", hard, why))
    for (const auto& h : hard) {
      const auto f = families.find(h.stem);
      add_scene(groups["hard: " + (f == families.end() ? std::string("other") : f->second)], h.scene, p);
    }
  add_near_edges(groups["constructed: edges 1 unit from a sample"], o.quick ? 300 : 3000);
  const int per = o.quick ? 15 : 120;
  for (const char* name : {"huge", "slivers", "pixel_centres", "snap_boundary", "near_crossing", "shared_edges"}) {
    const auto d = fuzz::distribution_by_name(name);
    if (!d) continue;
    for (int i = 0; i < per; ++i)
      add_scene(groups[std::string("generated ") + name], fuzz::sample_scene(std::uint64_t(i + 1), *d), p);
  }
  Section s;
  s.id = "oracle_modes";
  s.title = "The oracle's modes: double-only, filtered, exact";
  s.about =
      "Every (triangle, pixel centre) pair of the scenes below under the spec profile, decided three ways: exact "
      "(integer edge functions at every candidate corner: the truth), filtered (the judge's interval filter, "
      "exact only where it cannot decide) and double-only (the same corners in binary64, no error bound, no "
      "fallback). Stricter: a double-only certainty where the exact verdict is uncertain or the other certainty "
      "(a false alarm on a conformant device); looser: uncertain where the exact verdict is certain (a missed "
      "defect). Generated scenes: " +
      std::to_string(per) + " per distribution (seeds 1..); times per decision, one thread.";
  s.command = o.command(s.id);
  Table t;
  t.title = "Coverage decisions per mode";
  t.columns = {"group",
               "profile",
               "scenes",
               "decisions",
               "exact (ns each)",
               "filtered (ns each)",
               "double-only (ns each)",
               "exact fallback share",
               "filtered != exact",
               "double-only stricter",
               "double-only looser"};
  Plot pl;
  pl.file = "oracle_modes.svg";
  pl.title = "Oracle modes: time per decision against wrong verdicts";
  pl.x_label = "time per decision (ns)";
  pl.y_label = "wrong verdicts (stricter + looser)";
  pl.log_x = pl.log_y = true;
  Series sx{"exact", {}, false}, sf{"filtered (the judge)", {}, false}, sd{"double-only", {}, false};
  for (const auto& [name, g] : groups) {
    if (g.samples.empty()) continue;
    const Outcome m = measure(g, g.profile, o.budget());
    t.rows.push_back({name, g.profile.name, std::uint64_t(g.scenes), std::uint64_t(g.samples.size()), m.exact_ns,
                      m.filtered_ns, m.double_ns, m.fallback_share, m.filtered_wrong, m.stricter, m.looser});
    sx.points.push_back({m.exact_ns, 0, name});
    sf.points.push_back({m.filtered_ns, double(m.filtered_wrong), name});
    sd.points.push_back({m.double_ns, double(m.stricter + m.looser), name});
    if (m.stricter)
      s.findings.push_back(name + ": the double-only oracle is wrongly certain on " + std::to_string(m.stricter) +
                           " decisions, each a false alarm where a conformant device takes the other way");
    if (m.filtered_wrong)
      s.findings.push_back(name + ": the filtered oracle differs from the exact one on " +
                           std::to_string(m.filtered_wrong) + " decisions (a defect of the filter)");
  }
  pl.series = {sx, sf, sd};
  s.tables.push_back(t);
  s.plots.push_back(pl);
  return s;
}

}  // namespace rasterproof::bench
