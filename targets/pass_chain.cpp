// Multi-pass scenes on a target (pass_chain.hpp).
#include "targets/pass_chain.hpp"

#include <stdexcept>
#include <variant>

#include "scene/passes.hpp"

namespace rasterproof::targets {

namespace {

// A stage with each unresolved pass texture given texels of its size (its pass's clear colour):
// what a target is asked whether it can render.
scene::Scene with_placeholders(const scene::Scene& s, std::size_t i) {
  scene::Scene st = scene::stage(s, i);
  for (const scene::Pass& ps : s.passes) scene::resolve_pass(st, ps.name, image::Framebuffer::cleared(ps.framebuffer));
  return st;
}

// Stage i of `s` as the target receives it: a valid scene of its own, so the textures of passes
// not yet rendered (which the stage does not sample) are left out.
scene::Scene target_stage(const scene::Scene& s, std::size_t i) {
  scene::Scene st = scene::stage(s, i);
  std::erase_if(st.textures, [](const auto& e) { return std::holds_alternative<scene::PassOutput>(e.second.source); });
  return st;
}

class PassChainTarget final : public Target {
 public:
  explicit PassChainTarget(std::unique_ptr<Target> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  oracles::PrecisionProfile profile() const override { return inner_->profile(); }
  scene::FeatureSet supported_features() const override {
    scene::FeatureSet f = inner_->supported_features();
    f.add(scene::Feature::multi_pass), f.add(scene::Feature::pass_texture);
    return f;
  }

  std::optional<std::string> unsupported(const scene::Scene& s) const override {
    if (s.passes.empty()) return inner_->unsupported(s);
    for (std::size_t i = 0; i <= s.passes.size(); ++i)
      if (auto why = inner_->unsupported(with_placeholders(s, i)))
        return i < s.passes.size() ? "pass \"" + s.passes[i].name + "\": " + *why : *why;
    return std::nullopt;
  }

  // Step by step: each pass rendered with the outputs so far, its colour resolved into the scene,
  // then the scene's own draws.
  RenderResult render(const scene::Scene& s) override {
    if (s.passes.empty()) return inner_->render(s);
    scene::Scene out = s;
    for (std::size_t i = 0; i < s.passes.size(); ++i) {
      RenderResult r = inner_->render(target_stage(out, i));
      if (!r.ok()) {
        r.message = "pass \"" + s.passes[i].name + "\": " + r.message;
        return r;
      }
      try {
        scene::resolve_pass(out, s.passes[i].name, r.fb);
      } catch (const std::invalid_argument& e) {  // a target that gave no depth for a depth texture
        return RenderResult{RenderStatus::target_error, {}, std::string(e.what())};
      }
    }
    return inner_->render(target_stage(out, s.passes.size()));
  }

  // The scenes without passes in one batch of the inner target, the others one by one.
  std::vector<RenderResult> render_many(std::span<const scene::Scene> scenes) override {
    std::vector<scene::Scene> plain;
    std::vector<std::size_t> where;
    for (std::size_t i = 0; i < scenes.size(); ++i)
      if (scenes[i].passes.empty()) plain.push_back(scenes[i]), where.push_back(i);
    if (plain.size() == scenes.size()) return inner_->render_many(scenes);
    std::vector<RenderResult> out(scenes.size());
    std::vector<RenderResult> batch = inner_->render_many(plain);
    for (std::size_t k = 0; k < where.size(); ++k) out[where[k]] = std::move(batch[k]);
    for (std::size_t i = 0; i < scenes.size(); ++i)
      if (!scenes[i].passes.empty()) out[i] = render(scenes[i]);
    return out;
  }

  bool batches() const override { return inner_->batches(); }
  std::vector<std::string> take_usage_messages() override { return inner_->take_usage_messages(); }

 private:
  std::unique_ptr<Target> inner_;
};

}  // namespace

std::unique_ptr<Target> with_passes(std::unique_ptr<Target> inner) {
  if (!inner) return inner;
  return std::make_unique<PassChainTarget>(std::move(inner));
}

}  // namespace rasterproof::targets
