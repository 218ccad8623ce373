// Scenarios and the fragment operations on them (scenarios.hpp).
#include "oracles/scenarios.hpp"

#include <cmath>

#include "oracles/interval_fragment_ops.hpp"

namespace rasterproof::oracles {

namespace {

double width_sum(const Scenario& a) {
  double w = a.depth.width();
  for (const Iv& c : a.color) w += c.width();
  return w;
}

// Coverage: whether the fragment may cover the sample and may leave it, in this scenario. A
// fragment of a shared-edge pair whose pair this scenario has decided follows that decision;
// the first of an undecided pair decides it both ways.
void coverage_branches(const PixelFragment& f, const Relax& relax, const Scenario& sc, bool& can_cover,
                       bool& can_skip) {
  can_cover = true, can_skip = f.cover == Cover::may;
  if (f.pair >= 0 && relax.pairs != 0) {
    can_cover = relax.pairs == 1, can_skip = relax.pairs == 2;
  } else if (f.pair >= 0) {
    const std::uint32_t bit = 1u << f.pair;
    if (sc.decided & bit) {
      const bool first_took = sc.value & bit;
      const bool covers = f.role == 0 ? first_took : !first_took;
      // At most one: the second may also leave the sample the first left.
      can_cover = covers, can_skip = !covers || (f.at_most_one && f.role == 1 && !first_took);
    }
  }
}

// Blend, convert to stored units, write mask.
void write_color(const FragmentInput& in, bool unorm8, const PrecisionProfile& p, const Scenario& base, Scenario& out) {
  const scene::State& st = *in.state;
  const std::array<Iv, 4> c =
      st.blend ? blend_iv(*st.blend, in.color, base.color, unorm8, p.blend_lsb_error, p.blend_flushes_denormals)
               : in.color;
  const bool mask[4] = {st.write_mask.r, st.write_mask.g, st.write_mask.b, st.write_mask.a};
  for (int k = 0; k < 4; ++k) {
    if (!mask[k]) continue;
    if (unorm8) out.color[k] = to_unorm(c[k], 8, p.unorm);
    // rgba32f: either neighbouring float under both profiles (the reference's float-rounded
    // varyings re-enter double arithmetic; a 1-ULP difference was measured, seed 2643).
    else
      out.color[k] = c[k].finite() ? to_float32(c[k], UnormRounding::either_neighbour) : Iv::entire();
  }
}

// The stencil test, depth test and writes for one face the fragment may have (bit `face` of
// prim.faces: 0 front, 1 back, which selects the stencil state).
void face_operations(const FragmentInput& in, int face, const Relax& relax, bool unorm8, const PrecisionProfile& p,
                     const Scenario& base, std::vector<Scenario>& next) {
  const scene::State& st = *in.state;
  const scene::StencilFace* sf = nullptr;
  std::bitset<256> pass_set = base.stencil;
  if (in.stencil_on) {
    sf = face == 0 ? &st.stencil->front : &st.stencil->back;
    std::bitset<256> fail_set;
    pass_set.reset();
    const unsigned cm = sf->compare_mask & 0xff;
    for (unsigned v = 0; v < 256; ++v) {
      if (!base.stencil.test(v)) continue;
      if (compare_exact(sf->compare, sf->reference & cm, v & cm))
        pass_set.set(v);
      else
        fail_set.set(v);
    }
    if (fail_set.any()) {
      Scenario s = base;
      s.stencil = apply_stencil(fail_set, sf->fail, *sf);
      next.push_back(s);
    }
    if (pass_set.none()) return;
  }
  bool dpass = true, dfail = false;
  if (in.depth_on) {
    compare_iv(st.depth->compare, in.depth, base.depth, dpass, dfail);
    if (relax.depth_may) dpass = dfail = true;
  }
  if (dfail) {
    Scenario s = base;
    if (sf) s.stencil = apply_stencil(pass_set, sf->depth_fail, *sf);
    next.push_back(s);
  }
  if (!dpass) return;
  Scenario s = base;
  if (sf) s.stencil = apply_stencil(pass_set, sf->pass, *sf);
  if (in.depth_write) s.depth = in.depth;
  if (in.depth_write && in.depth_write_any_stencil) s.stencil.set();
  write_color(in, unorm8, p, base, s);
  next.push_back(s);
}

}  // namespace

Scenario merge(const Scenario& a, const Scenario& b) {
  Scenario r;
  for (int c = 0; c < 4; ++c) r.color[c] = hull(a.color[c], b.color[c]);
  r.depth = hull(a.depth, b.depth);
  r.stencil = a.stencil | b.stencil;
  const std::uint32_t agree = ~(a.value ^ b.value);
  r.decided = a.decided & b.decided & agree;
  r.value = a.value & r.decided;
  return r;
}

bool same_state(const Scenario& a, const Scenario& b) {
  for (int c = 0; c < 4; ++c)
    if (a.color[c].lo != b.color[c].lo || a.color[c].hi != b.color[c].hi) return false;
  return a.depth.lo == b.depth.lo && a.depth.hi == b.depth.hi && a.stencil == b.stencil && a.decided == b.decided &&
         a.value == b.value;
}

void add_distinct(std::vector<Scenario>& list, const Scenario& s) {
  for (const Scenario& c : list)
    if (same_state(c, s)) return;
  list.push_back(s);
}

void cap_scenarios(std::vector<Scenario>& list, EnvelopeStats& stats) {
  while (list.size() > std::size_t(kMaxScenarios)) {
    const Scenario last = list.back();
    list.pop_back();
    std::size_t best = 0;
    double best_w = INFINITY;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const double w = width_sum(merge(list[i], last)) - width_sum(list[i]);
      if (w < best_w) best_w = w, best = i;
    }
    list[best] = merge(list[best], last);
    ++stats.scenario_merges;
  }
}

void fragment_operations(const FragmentInput& in, const PixelFragment& f, const Relax& relax, bool unorm8,
                         const PrecisionProfile& p, const Scenario& sc, std::vector<Scenario>& next) {
  // 1. Coverage (and the pair's decision).
  bool can_cover, can_skip;
  coverage_branches(f, relax, sc, can_cover, can_skip);
  Scenario base = sc;
  if (can_skip) {
    Scenario s = base;
    if (f.pair >= 0 && f.role == 0) s.decided |= 1u << f.pair, s.value &= ~(1u << f.pair);
    next.push_back(s);
  }
  if (!can_cover) return;
  if (f.pair >= 0 && f.role == 0) base.decided |= 1u << f.pair, base.value |= 1u << f.pair;
  // 2. Alpha test: discarded, the pixel is unchanged (the pair stays decided).
  if (in.alpha_fail) next.push_back(base);
  if (!in.alpha_pass) return;
  // 3. Per possible face: stencil test, depth test, writes. Without a stencil test the face
  // does not matter: one face suffices.
  const Prim& t = *in.prim;
  for (int face = 0; face < 2; ++face) {
    if (!(t.faces & (1u << face))) continue;
    if (!in.stencil_on && face == 1 && (t.faces & 1)) continue;
    face_operations(in, face, relax, unorm8, p, base, next);
  }
}

}  // namespace rasterproof::oracles
