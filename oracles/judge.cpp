// The judge (judge.hpp): the verdict rule of one pixel (PixelJudge::judge), the loop over the
// framebuffer band by band with the fast pass's histories (judge()), and the verdict's JSON.
// The rgba8 loop is judge_rgba8.cpp, the explanation of a violation judge_explain.cpp.
#include "oracles/judge.hpp"

#include <algorithm>

#include "oracles/judge_pixels.hpp"

namespace rasterproof::oracles {

std::string_view reason_name(Reason r) {
  static constexpr std::string_view kNames[] = {
#define RP_X(n) #n,
      RP_REASONS(RP_X)
#undef RP_X
  };
  return kNames[static_cast<std::size_t>(r)];
}

bool inside(const PixelEnvelope& e, const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y,
            bool judge_stencil) {
  const std::size_t i = fb.index(x, y);
  for (const PixelState& st : e.states)
    if (color_inside_all(st, fb, i) && depth_inside(st, fb, i) && (!judge_stencil || stencil_inside(st, fb, i)))
      return true;
  return false;
}

void PixelJudge::judge(std::uint32_t x, std::uint32_t y, const FastPixel& fp, bool fast_inside) {
  const std::size_t i = target_.index(x, y);
  // 1. Inside a history of the fast pass: its own, or one it left pending. The width counted is
  //    that of the widest history tried (each is one of the envelope's states), or under
  //    EnvelopeWidths::full the envelope's.
  const FastPixel* tried[2] = {&fp, nullptr};
  int n_tried = 1;
  if (!fast_inside && (n_tried = o_.fast_histories(fp, std::int32_t(x), std::int32_t(y), alt_, tried)) > 0)
    for (int h = 0; h < n_tried && !fast_inside; ++h)
      fast_inside = fast_inside_state(*tried[h], clear_stencil_, target_, i);
  if (fast_inside && full_widths_) {
    ++v_.fast_pixels;
    count_envelope(x, y);
  } else if (fast_inside) {
    ++v_.fast_pixels;
    int bucket = 0;
    bool covered = false, instance = false;
    for (int h = 0; h < n_tried; ++h) {
      bucket = std::max(bucket, history_bucket(*tried[h]));
      covered |= !same_history(*tried[h], clear_history_);
      instance |= tried[h]->instance;
    }
    if (instance)
      ++v_.unmeasured;
    else
      count_width(bucket, covered);
  } else {
    // 2. Else inside the envelope.
    count_envelope(x, y);
  }
  // 3. The class: a violation (explained), else exact where the reference's value is the same.
  PixelClass c;
  if (!fast_inside && !inside(e_, target_, x, y)) {
    c = PixelClass::violation;
    ++v_.violation;
    Violation vi = explain(o_, target_, std::int32_t(x), std::int32_t(y), e_);
    ++v_.by_reason[static_cast<std::size_t>(vi.reason)];
    v_.violations.push_back(std::move(vi));
  } else {
    const bool same = reference_ && same_as_reference(target_, *reference_, i);
    c = same ? PixelClass::exact : PixelClass::permitted;
    ++(same ? v_.exact : v_.permitted);
  }
  v_.classes[i] = c;
}

void PixelJudge::count_envelope(std::uint32_t x, std::uint32_t y) {
  o_.evaluate(std::int32_t(x), std::int32_t(y), Relax{}, e_);
  // The widest state's widest channel: the judge accepts a value that fits one state, so two
  // discrete alternatives (covered or not, which of two fragments is on top) are each as narrow
  // as their own interval, not their hull (docs/oracles.md, "Envelope width").
  double w = 0;
  for (const PixelState& st : e_.states)
    for (const Iv& c : st.color) w = std::max(w, unorm8_ ? c.width() : c.width() * 255);
  count_width(width_bucket_of(w), !envelope_is(e_, o_.clear_state()));
}

void PixelJudge::judge_row(std::uint32_t y, const FastPixel* row) {
  for (std::uint32_t x = 0; x < v_.width; ++x)
    judge(x, y, row[x], row[x].single && fast_inside_state(row[x], clear_stencil_, target_, target_.index(x, y)));
}

double quantisation_lsb(const PrecisionProfile& p, scene::ColorFormat f) {
  return f == scene::ColorFormat::rgba8 && p.unorm == UnormRounding::either_neighbour ? 1 : 0;
}

// The rule of scene::draw_features for its `texture` and `lighting` features (a texture binding;
// a shading model other than unlit), without its scan of every vertex.
Family family_of(const scene::Scene& s) {
  Family f = Family::unlit;
  for (const scene::Draw& d : s.draws) {
    if (d.texture) return Family::textured;
    if (d.shading && d.shading->model != scene::ShadingModel::unlit) f = Family::lit;
  }
  return f;
}

std::string_view family_name(Family f) {
  static constexpr std::string_view kNames[] = {"unlit", "lit", "textured"};
  return kNames[static_cast<std::size_t>(f)];
}

namespace {
JudgeProgress g_progress;
}  // namespace

void set_judge_progress(JudgeProgress f) { g_progress = std::move(f); }

Verdict judge(const scene::Scene& s, const image::Framebuffer& target, const image::Framebuffer* reference,
              const PrecisionProfile& p, EnvelopeWidths widths) {
  if (s.framebuffer.samples > 1) return judge_multisample(s, target, reference, p);
  Verdict v;
  v.widths = widths;
  v.profile = p.name;
  v.width = s.framebuffer.width;
  v.height = s.framebuffer.height;
  v.quantisation = quantisation_lsb(p, s.framebuffer.color);
  v.family = family_of(s);
  SceneOracle o(s, p);
  // The fast pass aims its choices at the target's colours (envelope.hpp, set_fast_hint).
  if (s.framebuffer.color == scene::ColorFormat::rgba8 && target.color_format == scene::ColorFormat::rgba8 &&
      target.width == s.framebuffer.width && target.height == s.framebuffer.height &&
      target.color8.size() == target.pixels() * 4)
    o.set_fast_hint(target.color8.data());
  v.unmodelled_draws = o.unmodelled_draws();
  v.format_bounded_draws = o.format_bounded_draws();
  v.classes.assign(std::size_t(v.width) * v.height, PixelClass::permitted);
  PixelJudge pj(v, o, target, reference);
  // The common formats' loop on the stored integers (judge_rgba8.cpp).
  const bool depth_u = has_depth(target) && (target.depth_format == scene::DepthFormat::d16 ||
                                             target.depth_format == scene::DepthFormat::d24);
  const bool plain_u8 = widths == EnvelopeWidths::recorded && s.framebuffer.color == scene::ColorFormat::rgba8 &&
                        target.color_format == scene::ColorFormat::rgba8 &&
                        target.color8.size() == target.pixels() * 4 && (!has_depth(target) || depth_u) &&
                        target.stencil.empty();
  // Pixels out of every primitive's reach keep the clear state. Where it is one value, the rgba8
  // loop checks them against it directly, not through the band.
  ClearValue clear;
  if (plain_u8) clear = clear_value(o.clear_history(), depth_u);
  std::vector<FastPixel> band;
  std::array<SceneOracle::RowSpan, kEnvelopeTile> reach;
  for (std::uint32_t y0 = 0; y0 < v.height; y0 += kEnvelopeTile) {
    if (y0 > 0 && g_progress && !g_progress(y0, v.height)) throw JudgeStopped();
    // The fast pass's single histories for these rows (envelope.hpp): a value inside one is
    // inside the envelope; every other pixel is judged in full. With a clear point only the
    // pixels some primitive may reach are in the band.
    if (clear.point)
      o.fast_band(std::int32_t(y0), band, reach.data());
    else
      o.fast_band(std::int32_t(y0), band);
    for (std::uint32_t y = y0; y < std::min(v.height, y0 + kEnvelopeTile); ++y) {
      const FastPixel* row = &band[std::size_t(y - y0) * v.width];
      if (plain_u8)
        judge_row_rgba8(pj, y, row, clear, &reach[y - y0]);
      else
        pj.judge_row(y, row);
    }
  }
  v.coverage = o.coverage_stats;
  v.envelope = o.envelope_stats;
  return v;
}

nlohmann::json to_json(const Verdict& v, std::size_t max_violations) {
  nlohmann::json j;
  j["profile"] = v.profile;
  j["pixels"] = {{"exact", v.exact}, {"permitted", v.permitted}, {"violation", v.violation}};
  nlohmann::json reasons = nlohmann::json::object();
  for (std::size_t r = 0; r < kReasonCount; ++r)
    if (v.by_reason[r]) reasons[std::string(reason_name(Reason(r)))] = v.by_reason[r];
  j["violations_by_reason"] = reasons;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < v.violations.size() && k < max_violations; ++k) {
    const Violation& x = v.violations[k];
    list.push_back({{"x", x.x},
                    {"y", x.y},
                    {"reason", std::string(reason_name(x.reason))},
                    {"draw", x.draw},
                    {"primitive", x.primitive},
                    {"bound", x.bound}});
  }
  j["violations"] = list;
  const std::uint64_t fast = v.coverage.samples_fast, ex = v.coverage.samples_exact;
  j["statistics"] = {{"coverage_fast_decisions", fast},
                     {"coverage_exact_fallbacks", ex},
                     {"coverage_exact_fallback_rate", fast + ex ? double(ex) / double(fast + ex) : 0.0},
                     {"snap_fast", v.coverage.snap_fast},
                     {"snap_exact_rational", v.coverage.snap_exact},
                     {"clip_exact_rational", v.coverage.clip_exact},
                     {"clip_interval_filter", v.coverage.clip_filtered},
                     {"fragments", v.envelope.fragments},
                     {"shared_edge_pairs", v.envelope.pairs},
                     {"scenario_merges", v.envelope.scenario_merges},
                     {"pixels_fast_pass", v.fast_pixels},
                     {"fragments_fast_pass", v.envelope.fast_fragments},
                     {"envelope_width_histogram_lsb",
                      {{"0", v.width_histogram[0]},
                       {"1", v.width_histogram[1]},
                       {"2", v.width_histogram[2]},
                       {"3-4", v.width_histogram[3]},
                       {"5-8", v.width_histogram[4]},
                       {"9-16", v.width_histogram[5]},
                       {"17-64", v.width_histogram[6]},
                       {"65-254", v.width_histogram[7]},
                       {"255+", v.width_histogram[8]}}}};
  j["envelope"] = {{"family", std::string(family_name(v.family))},
                   {"covered_pixels", v.covered},
                   {"tight_pixels", v.tight},
                   {"unmeasured_pixels", v.unmeasured},
                   {"tight_share", v.covered ? nlohmann::json(v.tight_share()) : nlohmann::json()},
                   {"widths", v.widths == EnvelopeWidths::full ? "full" : "recorded"},
                   {"quantisation_lsb", v.quantisation},
                   {"tight_max_width_lsb", v.quantisation + kTightSlackLsb}};
  j["unmodelled_draws"] = v.unmodelled_draws;
  j["format_bounded_draws"] = v.format_bounded_draws;
  return j;
}

}  // namespace rasterproof::oracles
