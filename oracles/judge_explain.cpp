// Explaining a violation (judge_pixels.hpp, explain): the envelope relaxed one assumption at a
// time (envelope.hpp Relax) until it admits the target's value; the first relaxation that does
// names the reason and the responsible primitive (judge.hpp), and the state nearest to the
// target names the bound it broke.
#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "oracles/judge_pixels.hpp"

namespace rasterproof::oracles {

namespace {

constexpr int kMaxRelaxCandidates = 24;  // primitives tried one by one when explaining a pixel
// Explaining a pixel that a MUST fragment covers, a primitive is blamed for unexpected coverage
// only where it may cover a pixel within this many pixels (a rasterizer's coverage errors move
// edges by less than a pixel). Farther away, a primitive "covering" explains a value only by
// its extrapolated colour or depth matching by chance, and a shading error of the covering
// fragment is the likelier cause. Pixels: an explanation heuristic, not a tolerance (no verdict
// depends on it).
constexpr std::int32_t kBlameReachPx = 1;

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

std::string broken_bound(const PixelState& e, const image::Framebuffer& fb, std::size_t i) {
  for (int c = 0; c < 4; ++c) {
    if (color_inside(e, fb, i, c)) continue;
    const double v = image::stored_color(fb, i, c);
    return std::string("colour channel ") + "rgba"[c] + ": " + fmt(v) + " not in [" + fmt(e.color[c].lo) + ", " +
           fmt(e.color[c].hi) + "]";
  }
  if (!depth_inside(e, fb, i))
    return "depth: " + fmt(image::stored_depth(fb, i)) + " not in [" + fmt(e.depth.lo) + ", " + fmt(e.depth.hi) + "]";
  if (!stencil_inside(e, fb, i)) {
    std::string s = "stencil: " + std::to_string(fb.stencil[i]) + " not in {";
    int n = 0;
    for (unsigned v = 0; v < 256 && n < 8; ++v)
      if (e.stencil.test(v)) {
        if (n++) s += ",";
        s += std::to_string(v);
      }
    return s + (e.stencil.count() > 8 ? ",...}" : "}");
  }
  return "";
}

PixelState hull_state(const PixelEnvelope& e) { return {e.color, e.depth, e.stencil}; }

// Which planes of the target's pixel i lie outside state st (bits 0-3 the colour channels, 4
// depth, 5 stencil).
unsigned planes_off(const PixelState& st, const image::Framebuffer& fb, std::size_t i) {
  unsigned off = 0;
  for (int c = 0; c < 4; ++c) off |= unsigned(!color_inside(st, fb, i, c)) << c;
  off |= unsigned(!depth_inside(st, fb, i)) << 4;
  off |= unsigned(!stencil_inside(st, fb, i)) << 5;
  return off;
}

// How far the target's colour and depth lie outside st, in stored units (a NaN: infinitely).
double distance_off(const PixelState& st, const image::Framebuffer& fb, std::size_t i) {
  const auto out = [](Iv b, double v) {
    return std::isnan(v) ? INFINITY : v < b.lo ? b.lo - v : v > b.hi ? v - b.hi : 0;
  };
  double d = 0;
  for (int c = 0; c < 4; ++c) d += out(st.color[c], image::stored_color(fb, i, c));
  if (has_depth(fb)) d += out(st.depth, image::stored_depth(fb, i));
  return d;
}

// The state nearest to the target (fewest planes off): the one a violation is explained
// against. Of the states with the same planes off, the message names the bounds of the one the
// value is closest to (the value 88 against a scenario's [101, 101] rather than another's [0, 0]).
PixelState nearest_state(const PixelEnvelope& e, const image::Framebuffer& fb, std::size_t i) {
  int best = 99;
  PixelState r = hull_state(e);
  for (const PixelState& st : e.states) {
    // A colour channel off counts 1, the depth or the stencil 2.
    const unsigned off = planes_off(st, fb, i);
    const int bad = std::popcount(off & 0xfu) + 2 * int((off >> 4) & 1) + 2 * int((off >> 5) & 1);
    if (bad < best) best = bad, r = st;
  }
  return r;
}

PixelState closest_alike(const PixelEnvelope& e, const PixelState& nearest, const image::Framebuffer& fb,
                         std::size_t i) {
  const unsigned off = planes_off(nearest, fb, i);
  PixelState r = nearest;
  double best = distance_off(nearest, fb, i);
  for (const PixelState& st : e.states) {
    if (planes_off(st, fb, i) != off) continue;
    const double d = distance_off(st, fb, i);
    if (d < best) best = d, r = st;
  }
  return r;
}

}  // namespace

namespace {

// The relaxations tried at one violating pixel, in order; each step returns true once it has
// named the reason (and the primitive) in v.
class Explainer {
 public:
  Explainer(SceneOracle& o, const image::Framebuffer& fb, std::int32_t x, std::int32_t y, const PixelEnvelope& full)
      : o_(o), fb_(fb), x_(x), y_(y), i_(fb.index(std::uint32_t(x), std::uint32_t(y))), prims_(o.prims()) {
    v.x = x, v.y = y;
    const PixelState env = nearest_state(full, fb, i_);
    v.bound = broken_bound(closest_alike(full, env, fb, i_), fb, i_);
    color_ok_ = color_inside_all(env, fb, i_), depth_ok_ = depth_inside(env, fb, i_);
    o.fragments(x, y, Relax{}, frags_);
  }

  Violation run() {
    if (stencil_only() || texture_value()) return v;
    split_candidates();
    if (coverage_by(blamable_, Reason::unexpected_coverage) || shared_edge_pair() || depth_tests() || alpha_tests() ||
        coverage_by(must_, Reason::missing_coverage) || any_coverage() || depth_only())
      return v;
    colour();
    return v;
  }

  Violation v;

 private:
  const scene::Draw& draw_of(int prim) const { return o_.scene().draws[std::size_t(prims_[std::size_t(prim)].draw)]; }
  void set_prim(int pi) {
    if (pi < 0) return;
    v.draw = prims_[std::size_t(pi)].draw;
    v.primitive = prims_[std::size_t(pi)].prim;
  }
  bool found(Reason r, int prim) {
    v.reason = r;
    set_prim(prim);
    return true;
  }
  // The last fragment whose draw has `pred`, else the last fragment (-1: none).
  template <class Pred>
  int last_with(Pred pred) const {
    for (auto it = frags_.rbegin(); it != frags_.rend(); ++it)
      if (pred(draw_of(it->prim))) return it->prim;
    return frags_.empty() ? -1 : frags_.back().prim;
  }
  bool fits(const Relax& r) {
    const PixelEnvelope e = o_.evaluate(x_, y_, r);
    return inside(e, fb_, std::uint32_t(x_), std::uint32_t(y_));
  }

  // Colour and depth inside the nearest state: the stencil alone is off.
  bool stencil_only() {
    if (!(color_ok_ && depth_ok_)) return false;
    return found(Reason::stencil_value, last_with([](const scene::Draw& d) { return d.state.stencil.has_value(); }));
  }

  // 1. The last textured fragment here: where its draw's texel hull explains the value (the
  //    texture's per-sample bound left free: texture_envelope.hpp) and its not covering does
  //    not, the texture value is what broke.
  bool texture_value() {
    for (auto it = frags_.rbegin(); it != frags_.rend(); ++it) {
      if (!draw_of(it->prim).texture) continue;
      Relax hull;
      hull.texture_hull = true;
      Relax skip;
      skip.coverage_may_prim = it->prim;
      return fits(hull) && !fits(skip) && found(Reason::texel_out_of_bounds, it->prim);
    }
    return false;
  }

  // Candidates: every primitive binned at this pixel, split by their verdict here, and the
  // must-not ones that may be blamed (kBlameReachPx).
  void split_candidates() {
    std::vector<PixelFragment> all;
    Relax everything;
    everything.all_coverage_may = true;
    o_.fragments(x_, y_, everything, all);
    for (const auto& f : all) {
      bool present = false;
      Cover c = Cover::must_not;
      for (const auto& g : frags_)
        if (g.prim == f.prim) present = true, c = g.cover;
      if (!present)
        must_not_.push_back(f.prim);
      else if (c == Cover::must)
        must_.push_back(f.prim);
    }
    const bool covered =
        std::any_of(frags_.begin(), frags_.end(), [](const PixelFragment& f) { return f.cover == Cover::must; });
    for (int pi : must_not_) {
      bool near = !covered;
      for (std::int32_t dy = -kBlameReachPx; dy <= kBlameReachPx && !near; ++dy)
        for (std::int32_t dx = -kBlameReachPx; dx <= kBlameReachPx && !near; ++dx) {
          CoverageStats scratch;
          near = (dx != 0 || dy != 0) &&
                 classify(prims_[std::size_t(pi)], x_ + dx, y_ + dy, o_.profile(), scratch).cover != Cover::must_not;
        }
      if (near) blamable_.push_back(pi);
    }
  }

  // 2. and 5.: one primitive of `list` allowed to cover or not (the last ones first).
  bool coverage_by(const std::vector<int>& list, Reason reason) {
    int tried = 0;
    for (auto it = list.rbegin(); it != list.rend() && tried < kMaxRelaxCandidates; ++it, ++tried) {
      Relax r;
      r.coverage_may_prim = *it;
      if (fits(r)) return found(reason, *it);
    }
    return false;
  }

  // 2. Both primitives of a shared edge covered the sample (the exactly-once rule broken), or
  //    neither did.
  bool shared_edge_pair() {
    int paired = -1, paired_first = -1;
    for (const auto& f : frags_)
      if (f.pair >= 0) (f.role == 1 ? paired : paired_first) = f.prim;
    if (paired < 0) return false;
    Relax both;
    both.pairs = 1;
    if (fits(both)) return found(Reason::unexpected_coverage, paired);
    Relax neither;
    neither.pairs = 2;
    return fits(neither) && found(Reason::missing_coverage, paired_first);
  }

  // The last fragment whose colour matches the target's (within an LSB), -1: none.
  int matching_fragment() {
    for (auto it = frags_.rbegin(); it != frags_.rend(); ++it) {
      const auto c = o_.fragment_color(it->prim, x_, y_);
      bool match = true;
      for (int k = 0; k < 4 && match; ++k) {
        const double t = fb_.color_format == scene::ColorFormat::rgba8 ? fb_.color8[i_ * 4 + std::size_t(k)] / 255.0
                                                                       : double(fb_.color32f[i_ * 4 + std::size_t(k)]);
        match = widen(c[k], 1.0 / 255).contains(t) || (c[k].hi >= 1 && t >= 1) || (c[k].lo <= 0 && t <= 0);
      }
      if (match) return it->prim;
    }
    return -1;
  }

  // 3. Depth tests left free explain it, and the colour is that of a fragment present here: that
  //    fragment won (or lost) the depth test wrongly.
  bool depth_tests() {
    const bool any_depth_test = std::any_of(frags_.begin(), frags_.end(), [&](const PixelFragment& f) {
      const scene::Draw& d = draw_of(f.prim);
      return d.state.depth && d.state.depth->test;
    });
    if (!any_depth_test) return false;
    Relax r;
    r.depth_may = true;
    const int who = matching_fragment();
    if (!(fits(r) && (who >= 0 || color_ok_))) return false;
    return found(
        color_ok_ ? Reason::depth_value : Reason::wrong_depth_winner,
        who >= 0 ? who : last_with([](const scene::Draw& d) { return d.state.depth && d.state.depth->write; }));
  }

  // 4. Alpha tests left free.
  bool alpha_tests() {
    Relax r;
    r.alpha_may = true;
    return fits(r) &&
           found(Reason::alpha_test, last_with([](const scene::Draw& d) { return d.state.alpha_test.has_value(); }));
  }

  // Every coverage free (unless only primitives too far to blame could cover more).
  bool any_coverage() {
    if (!(must_not_.empty() || !blamable_.empty())) return false;
    Relax r;
    r.all_coverage_may = true;
    if (!fits(r)) return false;
    return found(must_not_.empty() ? Reason::missing_coverage : Reason::unexpected_coverage,
                 must_not_.empty() ? (must_.empty() ? -1 : must_.back()) : blamable_.back());
  }

  // The colour inside, the depth not: the depth value.
  bool depth_only() {
    if (!(color_ok_ && !depth_ok_)) return false;
    return found(Reason::depth_value,
                 last_with([](const scene::Draw& d) { return d.state.depth && d.state.depth->write; }));
  }

  // Nothing relaxed explains it: the colour. No primitive may cover this pixel, and letting one
  // cover it explains nothing: the pixel must keep its clear state, so the value is coverage by
  // nothing the scene draws (no draw to blame). Else the last fragment's blend or shading.
  void colour() {
    if (frags_.empty()) {
      v.reason = Reason::unexpected_coverage;
      v.bound = "no primitive may cover this pixel; " + v.bound;
      return;
    }
    const int last = frags_.back().prim;
    found(last >= 0 && draw_of(last).state.blend ? Reason::blend_out_of_bounds : Reason::shading_out_of_bounds, last);
  }

  SceneOracle& o_;
  const image::Framebuffer& fb_;
  const std::int32_t x_, y_;
  const std::size_t i_;
  const std::vector<Prim>& prims_;
  bool color_ok_ = false, depth_ok_ = false;
  std::vector<PixelFragment> frags_;
  std::vector<int> must_not_, must_, blamable_;
};

}  // namespace

Violation explain(SceneOracle& o, const image::Framebuffer& fb, std::int32_t x, std::int32_t y,
                  const PixelEnvelope& full) {
  return Explainer(o, fb, x, y, full).run();
}

}  // namespace rasterproof::oracles
