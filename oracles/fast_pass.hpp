// The fast pass's per-triangle constants (SceneOracle::fast_band, fast_pass.cpp): internal to
// the oracle, included by envelope_setup.cpp and fast_pass.cpp only.
//
// The box-centre instance of a triangle (vertices at their snapped boxes' centres, vertex values
// at their intervals' midpoints) is one of the instances every interval of evaluate() contains.
// The pass evaluates its barycentrics, colour and depth as planes in pixel indices, in doubles,
// and takes each value's rounding bound (`*_slop`) off the error budget, so its intervals stay
// inside evaluate()'s (docs/oracles.md "Speed"); a Phong-lit triangle's varyings the same way,
// then lit by evaluate()'s own interval lighting or, as the instance, in doubles with an error
// bound; a textured triangle's (s, t), sampled as the instance (FastVaryings).
#pragma once

#include <array>
#include <cstdint>

#include "oracles/envelope.hpp"

namespace rasterproof::oracles {

struct SceneOracle::FastSetup {
  // 0: not in the fast class, 1: affine colour, 2: perspective colour, 3: constant colour,
  // 4: Phong-lit, 5: textured (replace; sample_point).
  // Modes 4 and 5 follow the varyings of varyings_fast_[varyings]; mode 5 only as the instance,
  // where the judge's hint holds it (fast_tex_point).
  std::uint8_t mode = 0;
  int varyings = -1;      // modes 4 and 5: varyings_fast_[varyings]
  bool depth_ok = false;  // the depth plane (and bias) is evaluable
  // Barycentrics of the instance: b_k = bary0[k] + bary_dx[k] x + bary_dy[k] y.
  double bary0[3] = {}, bary_dx[3] = {}, bary_dy[3] = {};
  // Mode 1: the colour plane color0 + color_dx x + color_dy y per channel.
  std::array<double, 4> color0{}, color_dx{}, color_dy{};
  // Mode 2: persp_color0 + w1 persp_d1 + w2 persp_d2 with the perspective weights w1, w2 from
  // the barycentrics and inv_w (1 / w per vertex).
  std::array<double, 4> persp_color0{}, persp_d1{}, persp_d2{};
  double inv_w[3] = {};
  std::array<double, 4> color_slop{};  // rounding bound of the colour, per channel
  // The depth plane depth0 + depth_dx x + depth_dy y (with the bias depth_bias) and its rounding
  // bound; depth_d1, depth_d2: z1 - z0, z2 - z0 at the instance.
  double depth0 = 0, depth_dx = 0, depth_dy = 0, depth_slop = 0, depth_bias = 0, depth_d1 = 0, depth_d2 = 0;
  double zclamp_lo = 0, zclamp_hi = 1;  // depth clamp: the viewport's depth range
  // barycentrics()' box term of edges 1, 2 at subpixel (X, Y), over D (candidate positions):
  // B_k = (box_row |Y - box_cy| + box_col |X - box_cx| + box_const) / D.
  bool boxed = false;
  double box_row[3] = {}, box_col[3] = {}, box_const[3] = {}, box_cx[3] = {}, box_cy[3] = {};
  // The linearised bound's first-order part (BaryBox::linearised, geometry.cpp), a lower bound
  // of it: sum_j |b_j| lin_w[k][j] with lin_w[k][j] = W[k][j] / D (= |db_k/dX| hx_j + |db_k/dY|
  // hy_j, per subpixel), shrunk by its rounding; the spread is the smaller of the two.
  // lin_slack[k]: the rounding of the sum (2^-40 of its terms' magnitudes), taken off it.
  double lin_w[3][3] = {}, lin_slack[3] = {};
  // A piece that takes its primitive's values (Prim::cut_index), mode 2: its colour's weights
  // w_k = E_k / sum_j E_j from the primitive's homogeneous edge functions at the pixel's centre,
  // E_k = cut_e0[k] + cut_edx[k] x + cut_edy[k] y (the midpoints of DrawGeometry::CutSource's
  // coefficients through the viewport's midpoints: one instance of cut_value's intervals), within
  // weight_error of the exact ones; its colour planes are the original vertices' (persp_*), with
  // no spread (cut_value has none of the piece's vertex boxes or radii).
  // Its history holds the instance's values at the corners of cut_value's square (half side
  // cut_half), widened by the budget and the cut vertices' value error (cut_err, rounded down),
  // and for a piece of a polygon within the polygon's hull (cut_poly; else unbounded).
  bool cut = false;
  double cut_e0[3] = {}, cut_edx[3] = {}, cut_edy[3] = {}, cut_half = 0, cut_wmax = 0;
  std::array<double, 4> cut_err{};
  std::array<Iv, 4> cut_poly;
  std::array<Iv, 4> constant;    // mode 3: the fragment colour, stored units
  std::array<Iv, 4> constant_f;  // ... before conversion (blending)
  // fast_block's case (modes 1 and 2, UNORM8 colour without blending, UNORM depth without bias
  // or clamp, or no depth test) and fast_apply's constants there.
  bool block = false, depth_on = false, depth_write = false;
  scene::CompareOp depth_op = scene::CompareOp::always;
  // The depth budget: depth_budget_rel (|z| + depth_budget_grad pos) + depth_budget_lsb (UNORM),
  // with pos = |x| + |y|; depth_unorm_max = 2^n - 1.
  double depth_budget_rel = 0, depth_budget_grad = 0, depth_budget_lsb = 0, depth_unorm_max = 0;
  std::uint8_t mask = 0;  // colour write mask, bit k: channel k
  // The vertex values' own uncertainty that evaluate()'s interval expressions carry (their radii:
  // v0 + b1 (v1 - v0) + b2 (v2 - v0) spans v +- (r0 + b1 r1 + b2 r2) for the instance's b):
  // depth_radius for depth, color_radius0..2 per colour channel; bary_error / weight_error bound
  // the error of the instance's barycentrics / perspective weights (lower bounds of b and w use
  // them).
  double depth_radius[3] = {}, bary_error[3] = {}, weight_error = 0;
  std::array<double, 4> color_radius0{}, color_radius1{}, color_radius2{};
  bool depth_spreads = false, color_spreads = false;  // some depth_radius / color_radius nonzero

  // The set-up's steps (SceneOracle::fast_setup, in this order): the barycentric planes (their
  // magnitudes M and error bounds delta over the triangle's box, and D's relative error), the
  // depth plane, the colour (constant, or planes), the radii of the vertex values, fast_block's
  // constants. A false return leaves the triangle out of the fast class (mode 0).
  struct Planes {
    double M[3] = {}, delta[3] = {}, relD = 0;
  };
  bool set_barycentrics(const Prim& t, const BaryBox& bb, Planes& pl);
  bool set_weights(const Prim& t, const Planes& pl);
  void set_depth_plane(const Prim& t, const scene::State& st, const scene::Scene& s, const Planes& pl);
  void set_constant_color(const std::array<Iv, 4>& color, bool unorm8, const PrecisionProfile& p);
  bool set_color_planes(const Prim& t, std::uint8_t mode, const Planes& pl);
  // Modes 4 and 5: the perspective weights' constants (as set_color_planes for mode 2) and the
  // n varyings' instance planes in `ph`; false where a weight or a value is not finite or tiny.
  bool set_varyings(const Prim& t, const AttrPlane* planes, std::size_t n, bool perspective, const Planes& pl,
                    FastVaryings& ph);
  // A piece with Prim::cut_index: the cut weights' planes over the piece (its vertices' boxes; S:
  // subpixels a pixel); false where cut_value (its square of half side `half`) may not be bounded
  // at some pixel the pass visits or a bound is not tiny. Then mode 2's colour planes of the
  // original vertices (set_cut_colour), or modes 4 and 5's n varyings (the slots of `planes`).
  bool set_cut_weights(const Prim& t, const DrawGeometry::CutSource& c, const setup::ViewportIv& vp, double S,
                       double half);
  bool set_cut_colour(const Prim& t, const DrawGeometry::CutSource& c);
  double cut_slop(double v0, double d1, double d2) const;
  bool set_cut_varyings(const DrawGeometry::CutSource& c, const AttrPlane* planes, std::size_t n,
                        FastVaryings& ph) const;
  void set_radii(const Prim& t, const Planes& pl);
  void set_block(const scene::Framebuffer& fbd, const scene::State& st, const PrimSetup& su, const PrecisionProfile& p,
                 bool depth_used);

  // The pass's arithmetic shared by fast_apply and fast_block: the barycentrics' box spread H at
  // a pixel, the perspective weights w and their spread m, the vertex values' spread in the depth
  // budget, the lower bounds l of the weights that scale the colours' spread, and one channel's
  // narrowed ends.
  void box_spread(double S, double X, double Y, double& H1, double& H2) const;
  void persp_weights(double X, double Y, double H1, double H2, double& w1, double& w2, double& m1, double& m2) const;
  struct CutCorners {
    double w1[4], w2[4];
  };
  void cut_weights(double X, double Y, CutCorners& c) const;
  void cut_weights_at(double X, double Y, double& w1, double& w2) const;
  void cut_channel(int k, const PrimSetup& su, double pos, const CutCorners& c, double& lo, double& hi) const;
  double depth_spread(double X, double Y, double H1, double H2) const;
  void spread_weights(double X, double Y, double w1, double w2, double m1, double m2, double& l1, double& l2) const;
  void channel(int k, const PrimSetup& su, double X, double Y, double pos, double w1, double w2, double m1, double m2,
               double l1, double l2, double& lo, double& hi) const;
  // fast_block's budgets over a block of pixels: each a lower bound of the budget the per-pixel
  // arithmetic above computes at every pixel of the block. False: not bounded here (a non-finite
  // term, a weight sum not surely positive).
  struct BlockBudget {
    double ez = 0;               // depth
    std::array<double, 4> ec{};  // colour channels
  };
  bool block_budget(const PrimSetup& su, const PixelBox& b, BlockBudget& out) const;
};

// A Phong-lit triangle's ten varyings (world position, normal, colour: phong_planes_), or a
// textured one's two (s, t: the texture slots, as tex_input interpolates them), at the
// box-centre instance: v_k = v0[k] + w1 d1[k] + w2 d2[k] with the instance's interpolation
// weights (perspective: FastSetup::persp_weights; else the barycentrics), within slop[k] of the
// exact instance value (the weights' error times |d1| + |d2|, and the products' rounding).
// interpolate()'s interval holds the exact value widened by its budget
// attribute_ulps 2^-24 (fmax + 2 G pos) + attribute_abs_error, so it holds v_k widened by the
// budget less the slop; lit by phong_lit, those narrowed varyings give a colour inside
// evaluate()'s (every step is inclusion-isotone).
struct SceneOracle::FastVaryings {
  bool perspective = false;
  bool cut = false;   // a cut piece's: the weights are FastSetup::cut_weights_at's
  std::size_t n = 0;  // varyings in use (10 or 2)
  std::array<double, 10> v0{}, d1{}, d2{}, slop{}, fmax{}, G{};
  // Whether some pixel of `box` may narrow every varying: the budget, largest at the box's
  // farthest corner from the origin, above the slop (the reference profile's budget, 2^-48 of
  // the values, is not: its Phong triangles are followed by the instance's lit colour alone,
  // fast_phong_point, where the judge's hint holds it).
  bool budget_exceeds_slop(const SceneOracle& o, const PixelBox& box) const;
  bool narrows = false;  // budget_exceeds_slop over the triangle's box
  // The instance's weights w1, w2 at pixel (x, y) (perspective or affine, as the draw
  // interpolates); false outside [0, 1] by more than a rounding.
  bool weights(const FastSetup& f, double X, double Y, double& w1, double& w2) const;
  // The n varyings of the instance at (x, y) in `out`, each the value v_k within its slop;
  // `reference`: rounded to float (an interval of the two floats it may round to), as phong_lit
  // and tex_varying round the reference's. False where `weights` is.
  bool instance(const FastSetup& f, double X, double Y, bool reference, Mr* out) const;
};

}  // namespace rasterproof::oracles
