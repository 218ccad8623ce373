// The state space a campaign must cover, in pairs (docs/fuzzing.md, "Coverage of the state
// space"): the state variables of one draw and of its scene, their values, which variables exist
// only under another's value (a reflection only for a lit draw, a depth compare only with a depth
// buffer), the pairs of values of two different variables that one draw can combine, what a
// scene exercises, and a covering array: rows of values that together hold every such pair, which
// the `pairs` distribution (fuzz/generators/scene_gen.hpp) realises one row a scene.
//
// Variables (values in order; "off" first where the state can be absent):
//   scene: color_format, depth_format, stencil_buffer, viewport (full/custom), scissor;
//   draw:  topology, polygon_mode*, cull*, front_face* (* triangles only), provoking_vertex,
//          interpolation, depth_test (off or the compare op; with a depth buffer), depth_write
//          (with a depth test), depth_bias (with a depth buffer), depth_clamp, stencil_pass_op
//          (off or the front face's pass op; with a stencil buffer), alpha_test (off or the
//          op), blend_op (off or the colour op), write_mask (all/partial), vertex_color, shading
//          (unlit/flat/gouraud/phong), reflection and light (the types of the scene's lights;
//          lit draws only), texture (off or the function), projector, address (both axes),
//          filter (mag and min), mip, texture_format (textured draws only).
// A variable a scene leaves at several values at once (light types, the two address modes, mag
// and min filters) counts each of them.
#pragma once

#include <bit>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::fuzz {

struct StateVariable {
  std::string_view name;
  std::vector<std::string_view> values;
  int parent = -1;              // the variable this one exists under, or -1
  std::uint32_t parent_values;  // bit v: exists when the parent has value v
};

// The variables, parents before their children.
const std::vector<StateVariable>& state_variables();
int state_variable(std::string_view name);  // its index, or -1

// One draw's values: for each variable a bit mask of the values it has (0: the variable does not
// exist for this draw, e.g. a reflection of an unlit draw).
using DrawState = std::vector<std::uint32_t>;
std::vector<DrawState> draw_states(const scene::Scene& s);

// A pair of values of two different variables (a < b as variable indices).
struct StatePair {
  int a, va, b, vb;
  bool operator==(const StatePair&) const = default;
  std::string str() const;  // "cull=front & blend_op=min"
};

// Every pair one draw can combine: both variables can exist together with these values.
const std::vector<StatePair>& feasible_pairs();
// Dense index of a feasible pair (feasible_pairs()[i]), or -1.
int pair_index(int a, int va, int b, int vb);
// Calls f(i) for the index of every feasible pair the draw exercises.
template <class F>
void for_each_pair(const DrawState& d, F&& f) {
  for (std::size_t a = 0; a < d.size(); ++a)
    for (std::uint32_t ma = d[a]; ma; ma &= ma - 1)  // each value a has (its set bits)
      for (std::size_t b = a + 1; b < d.size(); ++b)
        for (std::uint32_t mb = d[b]; mb; mb &= mb - 1)
          if (const int i = pair_index(int(a), std::countr_zero(ma), int(b), std::countr_zero(mb)); i >= 0)
            f(std::size_t(i));
}

// The covering array: each row gives every variable one value (-1: the variable does not exist
// in that row); every feasible pair is in some row. Deterministic (the same rows on every machine).
using StateRow = std::vector<int>;
const std::vector<StateRow>& covering_rows();

}  // namespace rasterproof::fuzz
