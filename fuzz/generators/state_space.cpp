#include "fuzz/generators/state_space.hpp"

#include <algorithm>
#include <map>
#include <unordered_map>

namespace rasterproof::fuzz {

namespace {

using namespace scene;

constexpr std::uint32_t bit(int v) { return 1u << v; }
constexpr std::uint32_t all_but_first(std::size_t n) { return ((1u << n) - 1) & ~1u; }

// Indices of the variables (the order of kVariables).
enum Var : int {
  color_format,
  depth_format,
  stencil_buffer,
  viewport,
  scissor,
  topology,
  polygon_mode,
  cull,
  front_face,
  provoking_vertex,
  interpolation,
  depth_test,
  depth_write,
  depth_bias,
  depth_clamp,
  stencil_pass_op,
  alpha_test,
  blend_op,
  write_mask,
  vertex_color,
  shading,
  reflection,
  light,
  texture,
  projector,
  address,
  filter,
  mip,
  texture_format,
  kVarCount
};

const std::vector<std::string_view> kCompare = {
    "never", "less", "equal", "less_or_equal", "greater", "not_equal", "greater_or_equal", "always"};
const std::vector<std::string_view> kOffCompare = {
    "off", "never", "less", "equal", "less_or_equal", "greater", "not_equal", "greater_or_equal", "always"};
constexpr std::uint32_t kTriangles = bit(3) | bit(4) | bit(5);  // triangle list, strip, fan

std::vector<StateVariable> make_variables() {
  std::vector<StateVariable> v(kVarCount);
  const auto set = [&](Var i, std::string_view name, std::vector<std::string_view> values, int parent = -1,
                       std::uint32_t parent_values = 0) {
    v[i] = {name, std::move(values), parent, parent_values};
  };
  set(color_format, "color_format", {"rgba8", "rgba32f"});
  set(depth_format, "depth_format", {"none", "d16", "d24", "d32f"});
  set(stencil_buffer, "stencil_buffer", {"off", "on"});
  set(viewport, "viewport", {"full", "custom"});
  set(scissor, "scissor", {"off", "on"});
  set(topology, "topology",
      {"point_list", "line_list", "line_strip", "triangle_list", "triangle_strip", "triangle_fan"});
  set(polygon_mode, "polygon_mode", {"fill", "line", "point"}, topology, kTriangles);
  set(cull, "cull", {"none", "front", "back", "front_and_back"}, topology, kTriangles);
  set(front_face, "front_face", {"ccw", "cw"}, topology, kTriangles);
  set(provoking_vertex, "provoking_vertex", {"first", "last"});
  set(interpolation, "interpolation", {"perspective", "noperspective", "flat"});
  set(depth_test, "depth_test", kOffCompare, depth_format, all_but_first(4));
  set(depth_write, "depth_write", {"off", "on"}, depth_test, all_but_first(9));
  set(depth_bias, "depth_bias", {"off", "on"}, depth_format, all_but_first(4));
  set(depth_clamp, "depth_clamp", {"off", "on"});
  set(stencil_pass_op, "stencil_pass_op",
      {"off", "keep", "zero", "replace", "increment_and_clamp", "decrement_and_clamp", "invert", "increment_and_wrap",
       "decrement_and_wrap"},
      stencil_buffer, bit(1));
  set(alpha_test, "alpha_test", kOffCompare);
  set(blend_op, "blend_op", {"off", "add", "subtract", "reverse_subtract", "min", "max"});
  set(write_mask, "write_mask", {"all", "partial"});
  set(vertex_color, "vertex_color", {"off", "on"});
  set(shading, "shading", {"unlit", "flat", "gouraud", "phong"});
  set(reflection, "reflection", {"lambert", "phong", "blinn_phong"}, shading, all_but_first(4));
  set(light, "light", {"directional", "point", "spot"}, shading, all_but_first(4));
  set(texture, "texture", {"off", "replace", "modulate", "decal", "add"});
  set(projector, "projector", {"uv", "planar", "cylindrical", "spherical", "cube", "sphere_map"}, texture,
      all_but_first(5));
  set(address, "address", {"repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border", "mirror_clamp_to_edge"},
      texture, all_but_first(5));
  set(filter, "filter", {"nearest", "linear"}, texture, all_but_first(5));
  set(mip, "mip", {"none", "nearest", "linear"}, texture, all_but_first(5));
  set(texture_format, "texture_format", {"rgba8", "rgba32f"}, texture, all_but_first(5));
  return v;
}

// Whether values `va` of a and `vb` of b can exist together: following each one's parents up,
// every variable on the way keeps at least one allowed value.
bool feasible(int a, int va, int b, int vb) {
  const auto& vars = state_variables();
  std::map<int, std::uint32_t> allowed = {{a, bit(va)}, {b, bit(vb)}};
  for (int start : {a, b})
    for (int x = start; vars[std::size_t(x)].parent >= 0; x = vars[std::size_t(x)].parent) {
      const int p = vars[std::size_t(x)].parent;
      auto [it, fresh] = allowed.try_emplace(p, (1u << vars[std::size_t(p)].values.size()) - 1);
      it->second &= vars[std::size_t(x)].parent_values;
      if (it->second == 0) return false;
    }
  return true;
}

std::uint32_t pair_key(int a, int va, int b, int vb) {
  return std::uint32_t(a) << 24 | std::uint32_t(va) << 16 | std::uint32_t(b) << 8 | std::uint32_t(vb);
}

const std::unordered_map<std::uint32_t, int>& pair_indices() {
  static const std::unordered_map<std::uint32_t, int> m = [] {
    std::unordered_map<std::uint32_t, int> r;
    const auto& p = feasible_pairs();
    for (std::size_t i = 0; i < p.size(); ++i) r[pair_key(p[i].a, p[i].va, p[i].b, p[i].vb)] = int(i);
    return r;
  }();
  return m;
}

// Whether variable x exists in a row whose earlier variables are set.
bool exists_in(const StateRow& row, int x) {
  const StateVariable& v = state_variables()[std::size_t(x)];
  return v.parent < 0 || (row[std::size_t(v.parent)] >= 0 && (v.parent_values >> row[std::size_t(v.parent)] & 1u));
}

// The greedy construction: each row starts from the first pair not yet covered, sets the
// parents it needs, then gives every other variable that exists the value covering the most
// pairs not yet covered with the values already set (ties: a fixed-seed generator).
std::vector<StateRow> make_rows() {
  const auto& vars = state_variables();
  const auto& pairs = feasible_pairs();
  std::vector<char> covered(pairs.size(), 0);
  std::size_t left = pairs.size(), first = 0;
  std::uint64_t lcg = 0x2545f4914f6cdd1dull;
  const auto rnd = [&] { return (lcg = lcg * 6364136223846793005ull + 1442695040888963407ull) >> 33; };
  std::vector<StateRow> rows;
  while (left > 0) {
    while (covered[first]) ++first;
    StateRow row(vars.size(), -1);
    std::vector<char> fixed(vars.size(), 0);
    const StatePair& p = pairs[first];
    row[std::size_t(p.a)] = p.va, row[std::size_t(p.b)] = p.vb;
    fixed[std::size_t(p.a)] = fixed[std::size_t(p.b)] = 1;
    // The parents the pair needs: the lowest value that lets the child exist.
    for (int start : {p.a, p.b})
      for (int x = start; vars[std::size_t(x)].parent >= 0; x = vars[std::size_t(x)].parent) {
        const int par = vars[std::size_t(x)].parent;
        if (fixed[std::size_t(par)]) continue;
        int v = 0;
        while (!(vars[std::size_t(x)].parent_values >> v & 1u)) ++v;
        row[std::size_t(par)] = v, fixed[std::size_t(par)] = 1;
      }
    const auto gain = [&](int x, int v) {
      int g = 0;
      for (std::size_t y = 0; y < vars.size(); ++y) {
        if (int(y) == x || row[y] < 0) continue;
        const int i = int(y) < x ? pair_index(int(y), row[y], x, v) : pair_index(x, v, int(y), row[y]);
        if (i >= 0 && !covered[std::size_t(i)]) ++g;
      }
      return g;
    };
    for (std::size_t x = 0; x < vars.size(); ++x) {
      if (fixed[x]) continue;
      if (!exists_in(row, int(x))) continue;
      int best = 0, best_gain = -1;
      const int n = int(vars[x].values.size()), start = int(rnd() % std::uint64_t(n));
      for (int k = 0; k < n; ++k) {
        const int v = (start + k) % n;
        // A value whose children could not exist with the fixed ones is not taken.
        bool ok = true;
        for (std::size_t c = x + 1; c < vars.size(); ++c)
          if (fixed[c] && vars[c].parent == int(x) && !(vars[c].parent_values >> v & 1u)) ok = false;
        if (!ok) continue;
        if (const int g = gain(int(x), v); g > best_gain) best = v, best_gain = g;
      }
      row[x] = best;
    }
    // What the row covers.
    for (std::size_t a = 0; a < vars.size(); ++a)
      for (std::size_t b = a + 1; b < vars.size(); ++b)
        if (row[a] >= 0 && row[b] >= 0)
          if (const int i = pair_index(int(a), row[a], int(b), row[b]); i >= 0 && !covered[std::size_t(i)])
            covered[std::size_t(i)] = 1, --left;
    rows.push_back(std::move(row));
  }
  return rows;
}

std::uint32_t compare_bits(const std::optional<CompareOp>& op) { return op ? bit(int(*op) + 1) : bit(0); }

}  // namespace

const std::vector<StateVariable>& state_variables() {
  static const std::vector<StateVariable> v = make_variables();
  return v;
}

int state_variable(std::string_view name) {
  const auto& v = state_variables();
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return int(i);
  return -1;
}

std::string StatePair::str() const {
  const auto& v = state_variables();
  return std::string(v[std::size_t(a)].name) + "=" + std::string(v[std::size_t(a)].values[std::size_t(va)]) + " & " +
         std::string(v[std::size_t(b)].name) + "=" + std::string(v[std::size_t(b)].values[std::size_t(vb)]);
}

const std::vector<StatePair>& feasible_pairs() {
  static const std::vector<StatePair> p = [] {
    std::vector<StatePair> r;
    const auto& v = state_variables();
    for (int a = 0; a < int(v.size()); ++a)
      for (int b = a + 1; b < int(v.size()); ++b)
        for (int va = 0; va < int(v[std::size_t(a)].values.size()); ++va)
          for (int vb = 0; vb < int(v[std::size_t(b)].values.size()); ++vb)
            if (feasible(a, va, b, vb)) r.push_back({a, va, b, vb});
    return r;
  }();
  return p;
}

int pair_index(int a, int va, int b, int vb) {
  const auto& m = pair_indices();
  const auto it = m.find(pair_key(a, va, b, vb));
  return it == m.end() ? -1 : it->second;
}

const std::vector<StateRow>& covering_rows() {
  static const std::vector<StateRow> r = make_rows();
  return r;
}

std::vector<DrawState> draw_states(const Scene& s) {
  std::vector<DrawState> out;
  const Framebuffer& fb = s.framebuffer;
  for (const Draw& d : s.draws) {
    DrawState st(kVarCount, 0);
    st[color_format] = bit(int(fb.color));
    st[depth_format] = bit(int(fb.depth));
    st[stencil_buffer] = bit(fb.stencil ? 1 : 0);
    st[viewport] = bit(s.viewport ? 1 : 0);
    st[scissor] = bit(s.scissor ? 1 : 0);
    st[topology] = bit(int(d.topology));
    if (is_triangle(d.topology)) {
      st[polygon_mode] = bit(int(d.state.polygon_mode));
      st[cull] = bit(int(d.state.cull));
      st[front_face] = bit(int(d.state.front_face));
    }
    st[provoking_vertex] = bit(int(d.state.provoking_vertex));
    st[interpolation] = bit(int(d.state.interpolation));
    const std::optional<DepthState>& ds = d.state.depth;
    if (fb.depth != DepthFormat::none) {
      st[depth_test] = ds && ds->test ? compare_bits(ds->compare) : bit(0);
      if (ds && ds->test) st[depth_write] = bit(ds->write ? 1 : 0);
      st[depth_bias] = bit(ds && ds->bias ? 1 : 0);
    }
    st[depth_clamp] = bit(ds && ds->clamp ? 1 : 0);
    if (fb.stencil) st[stencil_pass_op] = d.state.stencil ? bit(int(d.state.stencil->front.pass) + 1) : bit(0);
    st[alpha_test] = d.state.alpha_test ? compare_bits(d.state.alpha_test->compare) : bit(0);
    st[blend_op] = d.state.blend ? bit(int(d.state.blend->color.op) + 1) : bit(0);
    st[write_mask] = bit(d.state.write_mask.all() ? 0 : 1);
    st[vertex_color] = bit(d.vertices.color.empty() ? 0 : 1);
    const bool lit = d.shading && d.shading->model != ShadingModel::unlit;
    st[shading] = bit(d.shading ? int(d.shading->model) : 0);
    if (lit) {
      st[reflection] = bit(int(d.shading->reflection));
      for (const Light& l : s.lights)
        if (l.type != LightType::ambient) st[light] |= bit(int(l.type) - 1);
    }
    if (d.texture) {
      const TextureBinding& t = *d.texture;
      st[texture] = bit(int(t.function) + 1);
      st[projector] = bit(int(t.projector.type));
      if (const auto sm = s.samplers.find(t.sampler); sm != s.samplers.end()) {
        st[address] = bit(int(sm->second.address[0])) | bit(int(sm->second.address[1]));
        st[filter] = bit(int(sm->second.mag)) | bit(int(sm->second.min));
        st[mip] = bit(int(sm->second.mip));
      }
      if (const auto tx = s.textures.find(t.texture); tx != s.textures.end())
        st[texture_format] = bit(int(tx->second.format));
    } else {
      st[texture] = bit(0);
    }
    out.push_back(std::move(st));
  }
  return out;
}

}  // namespace rasterproof::fuzz
