#include "fuzz/reduce.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <set>
#include <variant>

#include "scene/json.hpp"
#include "scene/validate.hpp"

namespace rasterproof::fuzz {

namespace {

using Clock = std::chrono::steady_clock;

// The predicate behind a budget: counts the tests, refuses every candidate once the budget is
// spent, and never tests an invalid scene.
class Oracle {
 public:
  Oracle(const StillFails& f, const ReduceBudget& b, ReduceStats& st) : f_(f), b_(b), st_(st), t0_(Clock::now()) {}
  bool spent() {
    st_.seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    if (st_.tests >= b_.max_tests || st_.seconds >= b_.max_seconds) st_.budget_exhausted = true;
    return st_.budget_exhausted;
  }
  // Tests `candidate`; when it still fails, it becomes `*s`.
  bool attempt(scene::Scene& s, scene::Scene candidate) {
    if (candidate == s || spent() || !scene::validate(candidate).empty()) return false;
    ++st_.tests;
    if (!f_(candidate)) return false;
    ++st_.accepted;
    s = std::move(candidate);
    return true;
  }

 private:
  const StillFails& f_;
  const ReduceBudget& b_;
  ReduceStats& st_;
  Clock::time_point t0_;
};

// A draw as a non-indexed list of its primitives in the order the Vulkan spec assembles them
// ("Triangle Strips", "Triangle Fans", "Line Strips": strip and fan vertex order kept, so each
// primitive keeps its provoking vertex), so that single primitives can be dropped.
scene::Draw as_list(const scene::Draw& d) {
  std::vector<std::uint32_t> refs;
  if (d.indices)
    refs = *d.indices;
  else
    for (std::uint32_t k = 0; k < d.vertices.position.size(); ++k) refs.push_back(k);
  std::vector<std::uint32_t> order;
  const std::size_t n = refs.size();
  switch (d.topology) {
    case scene::Topology::triangle_strip:
      for (std::size_t i = 0; i + 2 < n; ++i)
        order.insert(order.end(), {refs[i], refs[i + 1 + i % 2], refs[i + 2 - i % 2]});
      break;
    case scene::Topology::triangle_fan:
      for (std::size_t i = 1; i + 1 < n; ++i) order.insert(order.end(), {refs[i], refs[i + 1], refs[0]});
      break;
    case scene::Topology::line_strip:
      for (std::size_t i = 0; i + 1 < n; ++i) order.insert(order.end(), {refs[i], refs[i + 1]});
      break;
    default: order = refs;
  }
  scene::Draw out = d;
  out.indices.reset();
  if (scene::is_triangle(d.topology))
    out.topology = scene::Topology::triangle_list;
  else if (scene::is_line(d.topology))
    out.topology = scene::Topology::line_list;
  const auto pick = [&](auto& dst, const auto& src) {
    dst.clear();
    if (!src.empty())
      for (auto r : order) dst.push_back(src[r]);
  };
  pick(out.vertices.position, d.vertices.position), pick(out.vertices.color, d.vertices.color);
  pick(out.vertices.normal, d.vertices.normal), pick(out.vertices.uv, d.vertices.uv);
  pick(out.vertices.world_position, d.vertices.world_position), pick(out.vertices.tangent, d.vertices.tangent);
  return out;
}

bool is_list(const scene::Draw& d) {
  return !d.indices && (d.topology == scene::Topology::triangle_list || d.topology == scene::Topology::line_list ||
                        d.topology == scene::Topology::point_list);
}

template <class V>
void erase_range(V& v, std::size_t at, std::size_t n) {
  if (v.size() >= at + n) v.erase(v.begin() + std::ptrdiff_t(at), v.begin() + std::ptrdiff_t(at + n));
}

// Drops primitives [first, first + n) of a list draw.
scene::Draw without_primitives(scene::Draw d, std::size_t first, std::size_t n) {
  const std::size_t per = std::size_t(scene::vertices_per_primitive(d.topology));
  scene::Vertices& v = d.vertices;
  erase_range(v.position, first * per, n * per), erase_range(v.color, first * per, n * per);
  erase_range(v.normal, first * per, n * per), erase_range(v.uv, first * per, n * per);
  erase_range(v.world_position, first * per, n * per), erase_range(v.tangent, first * per, n * per);
  return d;
}

// Drops draws: half of them at a time, then quarters, ..., then one at a time.
bool drop_draws(scene::Scene& s, Oracle& o) {
  bool any = false;
  for (std::size_t chunk = s.draws.size() / 2; chunk >= 1; chunk /= 2)
    for (std::size_t at = 0; at < s.draws.size() && s.draws.size() > chunk;) {
      scene::Scene t = s;
      const std::size_t n = std::min(chunk, t.draws.size() - at);
      t.draws.erase(t.draws.begin() + std::ptrdiff_t(at), t.draws.begin() + std::ptrdiff_t(at + n));
      if (o.attempt(s, std::move(t)))
        any = true;
      else
        at += chunk;
    }
  return any;
}

// Index lists of an indexed list draw: drops index groups (one a primitive) in halves, ...,
// singles, keeping the draw indexed (the feature stays for the signature).
bool drop_indexed_primitives(scene::Scene& s, std::size_t i, Oracle& o) {
  const scene::Draw& d = s.draws[i];
  if (!d.indices || !(d.topology == scene::Topology::triangle_list || d.topology == scene::Topology::line_list ||
                      d.topology == scene::Topology::point_list))
    return false;
  bool any = false;
  const std::size_t per = std::size_t(scene::vertices_per_primitive(d.topology));
  const auto prims = [&] { return s.draws[i].indices->size() / per; };
  for (std::size_t chunk = prims() / 2; chunk >= 1; chunk /= 2)
    for (std::size_t at = 0; at < prims() && prims() > chunk;) {
      scene::Scene t = s;
      erase_range(*t.draws[i].indices, at * per, std::min(chunk, prims() - at) * per);
      if (o.attempt(s, std::move(t)))
        any = true;
      else
        at += chunk;
    }
  return any;
}

// Strips and fans keep their topology: the last vertices go (each ends one primitive; the
// first would change every later primitive's winding).
bool trim_strip(scene::Scene& s, std::size_t i, Oracle& o) {
  const scene::Draw& d = s.draws[i];
  if (d.indices || is_list(d)) return false;
  const std::size_t min_vertices = scene::is_line(d.topology) ? 2 : 3;
  if (d.vertices.position.size() <= min_vertices) return false;
  bool any = false;
  for (std::size_t chunk = (d.vertices.position.size() - min_vertices) / 2; chunk >= 1; chunk /= 2)
    while (s.draws[i].vertices.position.size() >= min_vertices + chunk) {
      const std::size_t n = s.draws[i].vertices.position.size();
      scene::Scene t = s;
      scene::Vertices& v = t.draws[i].vertices;
      for (auto* a : {&v.position, &v.color})
        if (a->size() == n) a->resize(n - chunk);
      if (v.normal.size() == n) v.normal.resize(n - chunk);
      if (v.uv.size() == n) v.uv.resize(n - chunk);
      if (v.world_position.size() == n) v.world_position.resize(n - chunk);
      if (v.tangent.size() == n) v.tangent.resize(n - chunk);
      if (!o.attempt(s, std::move(t))) break;
      any = true;
    }
  return any;
}

// Expands each draw to a list, then drops its primitives in halves, quarters, ..., singles
// (when the expansion changes the signature: drops index groups, or trims the strip or fan).
bool drop_primitives(scene::Scene& s, Oracle& o) {
  bool any = false;
  for (std::size_t i = 0; i < s.draws.size(); ++i) {
    any = drop_indexed_primitives(s, i, o) || any;
    any = trim_strip(s, i, o) || any;
    if (!is_list(s.draws[i])) {
      scene::Scene t = s;
      t.draws[i] = as_list(s.draws[i]);
      if (is_list(t.draws[i])) any = o.attempt(s, std::move(t)) || any;
    }
    if (!is_list(s.draws[i])) continue;
    const std::size_t per = std::size_t(scene::vertices_per_primitive(s.draws[i].topology));
    const auto prims = [&] { return s.draws[i].vertices.position.size() / per; };
    for (std::size_t chunk = prims() / 2; chunk >= 1; chunk /= 2)
      for (std::size_t at = 0; at < prims() && prims() > chunk;) {
        scene::Scene t = s;
        t.draws[i] = without_primitives(s.draws[i], at, std::min(chunk, prims() - at));
        if (o.attempt(s, std::move(t)))
          any = true;
        else
          at += chunk;
      }
  }
  return any;
}

bool drop_lights(scene::Scene& s, Oracle& o) {
  bool any = false;
  for (std::size_t i = 0; i < s.lights.size();) {
    scene::Scene t = s;
    t.lights.erase(t.lights.begin() + std::ptrdiff_t(i));
    if (o.attempt(s, std::move(t)))
      any = true;
    else
      ++i;
  }
  return any;
}

// Each draw's state blocks and features back to their defaults, one at a time.
bool reset_draw_state(scene::Scene& s, Oracle& o) {
  using Edit = void (*)(scene::Draw&);
  static constexpr std::array<Edit, 16> kEdits = {
      [](scene::Draw& x) { x.state.blend.reset(); },
      [](scene::Draw& x) { x.state.stencil.reset(); },
      [](scene::Draw& x) { x.state.alpha_test.reset(); },
      [](scene::Draw& x) { x.state.depth.reset(); },
      [](scene::Draw& x) {
        if (x.state.depth) x.state.depth->bias.reset();
      },
      [](scene::Draw& x) { x.texture.reset(); },
      [](scene::Draw& x) { x.shading.reset(); },
      [](scene::Draw& x) { x.vertices.color.clear(); },
      [](scene::Draw& x) { x.state.write_mask = {}; },
      [](scene::Draw& x) { x.state.cull = scene::CullMode::none; },
      [](scene::Draw& x) { x.state.front_face = scene::FrontFace::ccw; },
      [](scene::Draw& x) { x.state.polygon_mode = scene::PolygonMode::fill; },
      [](scene::Draw& x) { x.state.provoking_vertex = scene::ProvokingVertex::first; },
      [](scene::Draw& x) { x.state.interpolation = scene::Interpolation::perspective; },
      [](scene::Draw& x) { x.state.line_width = 1, x.state.point_size = 1; },
      [](scene::Draw& x) { x.model.reset(); }};
  bool any = false;
  for (std::size_t i = 0; i < s.draws.size(); ++i)
    for (Edit edit : kEdits) {
      scene::Scene t = s;
      edit(t.draws[i]);
      any = o.attempt(s, std::move(t)) || any;
    }
  return any;
}

bool reset_scene_state(scene::Scene& s, Oracle& o) {
  bool any = false;
  for (int k = 0; k < 2; ++k) {
    scene::Scene t = s;
    if (k == 0)
      t.scissor.reset();
    else
      t.viewport.reset();
    any = o.attempt(s, std::move(t)) || any;
  }
  return any;
}

// `x` with `digits` decimal digits after the point.
float rounded(float x, int digits) {
  const double scale = std::pow(10.0, digits);
  return float(std::round(double(x) * scale) / scale);
}

// Moves one vertex attribute array towards simpler values: for 0, 1 and 2 decimal digits, the
// whole vertex at once, then (at the coarsest level that failed as a whole) each component.
template <class V, class Get>
bool simplify_attribute(scene::Scene& s, std::size_t draw, std::size_t vertex, Get get, Oracle& o) {
  bool any = false;
  for (int digits = 0; digits <= 2; ++digits) {
    scene::Scene t = s;
    V& v = get(t.draws[draw].vertices)[vertex];
    for (float& c : v) c = rounded(c, digits);
    if (o.attempt(s, std::move(t))) return true;
  }
  for (std::size_t c = 0; c < std::tuple_size_v<V>; ++c)
    for (int digits = 0; digits <= 2; ++digits) {
      scene::Scene t = s;
      float& x = get(t.draws[draw].vertices)[vertex][c];
      x = rounded(x, digits);
      if (o.attempt(s, std::move(t))) {
        any = true;
        break;
      }
    }
  return any;
}

bool simplify_coordinates(scene::Scene& s, Oracle& o) {
  bool any = false;
  // Every accepted candidate replaces `s`, so the draw is looked up again each time (never a
  // reference held across an attempt).
  const auto vertices = [&](std::size_t i) -> const scene::Vertices& { return s.draws[i].vertices; };
  for (std::size_t i = 0; i < s.draws.size(); ++i)
    for (std::size_t k = 0; k < vertices(i).position.size(); ++k) {
      any = simplify_attribute<scene::Vec4>(
                s, i, k, [](scene::Vertices & x) -> auto& { return x.position; }, o) ||
            any;
      if (k < vertices(i).color.size())
        any = simplify_attribute<scene::Vec4>(
                  s, i, k, [](scene::Vertices & x) -> auto& { return x.color; }, o) ||
              any;
      if (k < vertices(i).uv.size())
        any = simplify_attribute<scene::Vec2>(
                  s, i, k, [](scene::Vertices & x) -> auto& { return x.uv; }, o) ||
              any;
      if (k < vertices(i).normal.size())
        any = simplify_attribute<scene::Vec3>(
                  s, i, k, [](scene::Vertices & x) -> auto& { return x.normal; }, o) ||
              any;
      if (k < vertices(i).world_position.size())
        any = simplify_attribute<scene::Vec3>(
                  s, i, k, [](scene::Vertices & x) -> auto& { return x.world_position; }, o) ||
              any;
      if (k < vertices(i).tangent.size())
        any = simplify_attribute<scene::Vec3>(
                  s, i, k, [](scene::Vertices & x) -> auto& { return x.tangent; }, o) ||
              any;
    }
  return any;
}

// Textures, samplers and materials no draw names, passes no kept texture shows, the lights of a
// scene nothing is lit in, and the attributes no draw reads.
void tidy(scene::Scene& s, Oracle& o) {
  scene::Scene t = s;
  std::set<std::string> tex, smp, mat;
  bool lit = false;
  const auto tidy_draw = [&](scene::Draw& dr) {
    if (dr.texture) tex.insert(dr.texture->texture), smp.insert(dr.texture->sampler);
    for (const auto* m : {&dr.displacement, &dr.bump})
      if (*m) tex.insert((*m)->texture), smp.insert((*m)->sampler);
    if (dr.shadow) tex.insert(dr.shadow->texture), smp.insert(dr.shadow->sampler);
    if (dr.shading) mat.insert(dr.shading->material), lit = lit || dr.shading->model != scene::ShadingModel::unlit;
    const bool positional = dr.texture && dr.texture->projector.type != scene::ProjectorType::uv;
    if (!dr.shading && !positional) dr.vertices.world_position.clear();
    if (!dr.shading && !positional && !dr.displacement) dr.vertices.normal.clear();
    if (!dr.texture && !dr.displacement && !dr.bump) dr.vertices.uv.clear();
    if (!dr.bump) dr.vertices.tangent.clear();
  };
  for (scene::Draw& dr : t.draws) tidy_draw(dr);
  // Last pass first: a pass samples only earlier ones, so what it names is known before them.
  const auto shown = [&](const std::string& pass) {
    for (const std::string& name : tex)
      if (const auto it = t.textures.find(name); it != t.textures.end())
        if (const auto* po = std::get_if<scene::PassOutput>(&it->second.source); po && po->pass == pass) return true;
    return false;
  };
  for (std::size_t i = t.passes.size(); i-- > 0;) {
    if (!shown(t.passes[i].name)) {
      t.passes.erase(t.passes.begin() + std::ptrdiff_t(i));
      continue;
    }
    for (scene::Draw& dr : t.passes[i].draws) tidy_draw(dr);
  }
  std::erase_if(t.textures, [&](const auto& e) { return !tex.count(e.first); });
  std::erase_if(t.samplers, [&](const auto& e) { return !smp.count(e.first); });
  std::erase_if(t.materials, [&](const auto& e) { return !mat.count(e.first); });
  if (!lit) t.lights.clear();
  o.attempt(s, std::move(t));
}

scene::Scene reduce_with(scene::Scene s, Oracle& o) {
  for (bool progress = true; progress && !o.spent();) {
    progress = drop_draws(s, o);
    progress = drop_primitives(s, o) || progress;
    progress = drop_lights(s, o) || progress;
    progress = reset_draw_state(s, o) || progress;
    progress = reset_scene_state(s, o) || progress;
    if (!progress) progress = simplify_coordinates(s, o);
  }
  tidy(s, o);
  return s;
}

}  // namespace

std::string SceneSize::str() const {
  const auto n = [](std::size_t k, const char* what) { return std::to_string(k) + " " + what + (k == 1 ? "" : "s"); };
  return n(draws, "draw") + ", " + n(primitives, "primitive") + ", " + n(lights, "light") + ", " +
         std::to_string(json_bytes) + " bytes";
}

SceneSize scene_size(const scene::Scene& s) {
  SceneSize z;
  z.draws = s.draws.size();
  z.lights = s.lights.size();
  for (const scene::Draw& d : s.draws) {
    const scene::Draw l = as_list(d);
    z.primitives += l.vertices.position.size() / std::size_t(scene::vertices_per_primitive(l.topology));
  }
  z.json_bytes = scene::to_json_string(s).size();
  return z;
}

scene::Scene reduce_scene(scene::Scene s, const StillFails& still_fails, const ReduceBudget& budget,
                          ReduceStats* stats) {
  ReduceStats local;
  ReduceStats& st = stats ? *stats : local;
  Oracle o(still_fails, budget, st);
  s = reduce_with(std::move(s), o);
  o.spent();
  return s;
}

scene::Scene reduce_generated(const rc::Shrinkable<GeneratedScene>& generated, const StillFails& still_fails,
                              const ReduceBudget& budget, ReduceStats* stats) {
  ReduceStats local;
  ReduceStats& st = stats ? *stats : local;
  Oracle o(still_fails, budget, st);
  rc::Shrinkable<GeneratedScene> cur = generated;
  scene::Scene s = cur.value().scene;
  // The shrink tree: the first shrink that still fails becomes the current scene, until none does.
  for (bool progress = true; progress && !o.spent();) {
    progress = false;
    auto shrinks = cur.shrinks();
    for (auto next = shrinks.next(); next && !o.spent(); next = shrinks.next())
      if (o.attempt(s, next->value().scene)) {
        cur = *next, progress = true;
        break;
      }
  }
  s = reduce_with(std::move(s), o);
  o.spent();
  return s;
}

}  // namespace rasterproof::fuzz
