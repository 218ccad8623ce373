// `rasterproof check SCENE... --target T [--inject F]... [--profile P] [--json FILE] [--report DIR]`: render each
// scene on a target, judge it against the oracles' envelope, print a summary per scene (pixels
// exact / permitted / violation, the first violations with their reason, draw and primitive),
// with --report the HTML report too (docs/reports.md).
// Exit codes (README.md, exit codes): 0 every scene clean; 1 a violation; 2 bad usage or bad input (scene
// errors with their JSON paths, unknown target / fault / profile); 3 target error (the target
// failed to render, e.g. an unsupported feature, or with RASTERPROOF_VK_VALIDATION=1 a Vulkan
// validation-layer message).
// The profile: `target` (default) is the target's own report (the reference target: the
// `reference` profile); `spec` judges by the Vulkan spec's promises alone.
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "oracles/judge.hpp"
#include "oracles/profile.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "reports/results.hpp"
#include "scene/json.hpp"
#include "targets/target.hpp"
#include "targets/vulkan_target.hpp"
#ifdef RASTERPROOF_HAVE_TARGETS
#include "gate/report.hpp"
#include "reports/case_artifacts.hpp"
#include "reports/html.hpp"
#include "scene/features.hpp"
#endif

namespace rasterproof::cli {

void register_check(CLI::App& app, int& exit_code) {
  struct Opts {
    std::vector<std::string> scenes, inject;
    std::string target = "reference", profile = "target", json, report;
    int show = 5;
    double timeout_s = 60;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("check", "Render scenes on a target and judge every pixel");
  sub->add_option("scenes", o->scenes, "Scene files (JSON)")->required();
  sub->add_option("--target", o->target, "Target to judge: reference, vulkan[:NAME], exec:COMMAND")
      ->capture_default_str();
  sub->add_option("--inject", o->inject,
                  "Switch on a fault of the reference target (repeatable; `rasterproof faults`)")
      ->allow_extra_args(false);
  sub->add_option("--profile", o->profile,
                  "Precision profile: target (the target's own), spec or reference")
      ->capture_default_str();
  sub->add_option("--json", o->json, "Write the verdicts and statistics as JSON to this file");
  sub->add_option("--show", o->show, "Violations to print per scene")->capture_default_str();
  sub->add_option("--timeout", o->timeout_s, "Seconds an exec target may take for a scene, reading its outputs included")
      ->check(seconds_limit())
      ->capture_default_str();
#ifdef RASTERPROOF_HAVE_TARGETS
  sub->add_option("--report", o->report, "Write the HTML report into this folder (DIR/index.html; docs/reports.md)");
#endif
  sub->callback([o, &exit_code] {
    pipeline::RenderOptions target_opt;
    for (const std::string& name : o->inject) {
      const auto f = pipeline::fault_from_name(name);
      if (!f) {
        std::cerr << "rasterproof check: unknown fault '" << name
                  << "' (`rasterproof faults` lists them)\n";
        exit_code = 2;
        return;
      }
      target_opt.faults.add(*f);
    }
    std::string error;
    targets::TargetOptions topt;
    topt.inject = target_opt.faults;
    topt.exec_timeout_s = o->timeout_s;
    bool target_error = false;
    std::unique_ptr<targets::Target> tgt = targets::make_target(o->target, topt, error, &target_error);
    if (!tgt) {
      std::cerr << "rasterproof check: " << error << "\n";
      exit_code = target_error ? 3 : 2;
      return;
    }
    oracles::PrecisionProfile profile;
    if (o->profile == "target") {
      profile = tgt->profile();
    } else if (!oracles::profile_by_name(o->profile, target_opt.subpixel_bits, profile)) {
      std::cerr << "rasterproof check: unknown profile '" << o->profile
                << "' (available: target, spec, reference)\n";
      exit_code = 2;
      return;
    }
    nlohmann::json report = nlohmann::json::array();
    reports::RunResults run;  // the same for the HTML report
    run.suite = "check";
    run.target = o->target;
    run.target_name = tgt->name();
    run.profile = profile.name;
    run.inject = o->inject;
    run.command = "rasterproof check";
    for (const std::string& p : o->scenes) run.command += " " + p;
    run.command += " --target " + o->target;
    for (const std::string& f : o->inject) run.command += " --inject " + f;
    if (o->profile != "target") run.command += " --profile " + o->profile;
    const auto add_case = [&](const std::string& path, reports::Status st, const std::string& message) -> reports::CaseResult& {
      reports::CaseResult c;
      c.name = c.path = path;
      c.status = st;
      c.message = message;
      c.attempts = 1;
      run.cases.push_back(std::move(c));
      return run.cases.back();
    };
    int worst = 0;
    for (const std::string& path : o->scenes) {
      scene::LoadResult r = scene::load_scene_file(path);
      if (!r.ok()) {
        for (const auto& d : r.errors) std::cerr << path << ": " << d.str() << "\n";
        worst = std::max(worst, 2);
        report.push_back({{"scene", path}, {"status", "bad_input"}});
        add_case(path, reports::Status::fail, "bad scene: " + r.errors.front().str()).bad_input = true;
        continue;
      }
      image::Framebuffer target, reference;
      try {
        targets::RenderResult rr = tgt->render(*r.scene);
        if (rr.status == targets::RenderStatus::skip) {
          std::cout << path << ": SKIP (target " << tgt->name() << "): " << rr.message << "\n";
          report.push_back({{"scene", path}, {"status", "skip"}, {"reason", rr.message}});
          add_case(path, reports::Status::skip, rr.message);
          continue;
        }
        if (!rr.ok()) {
          std::cerr << "rasterproof check: " << path << ": target " << tgt->name() << ": "
                    << targets::to_string(rr.status) << ": " << rr.message << "\n";
          worst = std::max(worst, 3);
          report.push_back({{"scene", path}, {"status", std::string(targets::to_string(rr.status))},
                            {"error", rr.message}});
          add_case(path, rr.status == targets::RenderStatus::timeout ? reports::Status::timeout : reports::Status::crash,
                   rr.message);
          continue;
        }
        target = std::move(rr.fb);
        // With the validation layer on (RASTERPROOF_VK_VALIDATION=1), any message is a target
        // error of this scene: the Vulkan usage, not the rendering, is wrong.
        if (auto* vk = dynamic_cast<targets::VulkanTarget*>(tgt.get()); vk && vk->validation_enabled()) {
          const std::vector<std::string> msgs = vk->validation_messages();
          vk->clear_validation_messages();
          if (!msgs.empty()) {
            std::cerr << "rasterproof check: " << path << ": target " << tgt->name() << ": "
                      << msgs.size() << " validation message(s), first: " << msgs.front() << "\n";
            worst = std::max(worst, 3);
            report.push_back({{"scene", path}, {"status", "validation"}, {"error", msgs.front()}});
            add_case(path, reports::Status::crash, msgs.front());
            continue;
          }
        }
        reference = pipeline::render(*r.scene, pipeline::RenderOptions{});
      } catch (const std::exception& e) {
        std::cerr << "rasterproof check: " << path << ": target error: " << e.what() << "\n";
        worst = std::max(worst, 3);
        report.push_back({{"scene", path}, {"status", "target_error"}, {"error", e.what()}});
        add_case(path, reports::Status::crash, e.what());
        continue;
      }
      const oracles::Verdict v = oracles::judge(*r.scene, target, &reference, profile);
      std::cout << path << ": " << (v.clean() ? "PASS" : "FAIL") << " (profile " << v.profile
                << ", target " << tgt->name();
      for (const auto& f : o->inject) std::cout << " +" << f;
      std::cout << "): " << v.exact << " exact, " << v.permitted << " permitted, " << v.violation
                << " violation\n";
      if (!v.unmodelled_draws.empty()) {
        std::cout << "  note: colour of draw(s)";
        for (int d : v.unmodelled_draws) std::cout << " " << d;
        std::cout << " bounded by the texel hull only (texturing not judged per sample there:"
                     " lines, points, polygon mode, or incomplete texture inputs)\n";
      }
      if (!v.format_bounded_draws.empty()) {
        std::cout << "  note: colour of draw(s)";
        for (int d : v.format_bounded_draws) std::cout << " " << d;
        std::cout << " bounded by the texture format's range only (anisotropic filtering is"
                     " implementation-dependent: textures.adoc, Texel Anisotropic Filtering)\n";
      }
      for (std::size_t k = 0; k < v.violations.size() && int(k) < o->show; ++k) {
        const auto& x = v.violations[k];
        std::cout << "  (" << x.x << "," << x.y << ") " << oracles::reason_name(x.reason)
                  << " draw " << x.draw << " primitive " << x.primitive << ": " << x.bound << "\n";
      }
      if (!v.clean()) worst = std::max(worst, 1);
      nlohmann::json j = oracles::to_json(v);
      j["scene"] = path;
      j["target"] = tgt->name();
      j["inject"] = o->inject;
      j["status"] = v.clean() ? "pass" : "fail";
      report.push_back(std::move(j));
      reports::CaseResult& c = add_case(path, v.clean() ? reports::Status::pass : reports::Status::fail, "");
      c.exact = v.exact, c.permitted = v.permitted, c.violation = v.violation;
      for (std::size_t k = 0; k < oracles::kReasonCount; ++k)
        if (v.by_reason[k]) c.reasons.emplace_back(oracles::reason_name(static_cast<oracles::Reason>(k)));
      for (std::size_t k = 0; k < v.violations.size() && k < 20; ++k) {
        const auto& x = v.violations[k];
        c.violations.push_back({x.x, x.y, x.draw, x.primitive, std::string(oracles::reason_name(x.reason)), x.bound});
      }
#ifdef RASTERPROOF_HAVE_TARGETS
      for (scene::Feature f : scene::features(*r.scene).list()) c.features.emplace_back(scene::to_string(f));
      if (!o->report.empty())
        reports::write_case_artifacts(*r.scene, target, &reference, profile, v,
                                      std::filesystem::path(o->report) / "cases" / reports::case_slug(path));
#endif
    }
    if (!o->json.empty()) {
      std::ofstream out(o->json);
      out << report.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
      if (!out) {
        std::cerr << "rasterproof check: cannot write " << o->json << "\n";
        worst = std::max(worst, 3);
      }
    }
#ifdef RASTERPROOF_HAVE_TARGETS
    if (!o->report.empty()) {
      gate::ReportOptions ro;
      ro.out = o->report;
      ro.render = gate::ReportRender::none;  // every judged scene's folder is written above
      if (gate::write_report(run, ro, std::cerr)) worst = std::max(worst, 3);
    }
#endif
    // Bad input outranks a violation in the exit code only when nothing was judged wrong.
    exit_code = worst == 1 ? 1 : worst;
  });
}

}  // namespace rasterproof::cli
