// `rasterproof check SCENE... --target T [--inject F]... [--profile P] [--json FILE] [--report DIR]
// [--timeout S] [--envelope-width recorded|full]`: render each scene on a target, judge it
// against the oracles' envelope, print a summary per scene (pixels exact / permitted / violation,
// the envelope's tightness, the first violations with their reason, draw and primitive), with
// several scenes the tightness over all of them per family, with --report the HTML report too
// (docs/reports.md). --envelope-width full evaluates every pixel's envelope for the widths
// (oracles::EnvelopeWidths; docs/oracles.md, "Envelope width").
// A scene that is bad input is reported and the others are still judged. On a terminal a
// progress line follows a long run. SIGINT or SIGTERM stops it cleanly: the scenes judged so far
// are written to --json and --report, and the exit code is 130.
// Exit codes (README.md, exit codes): 0 every scene clean; 1 a violation; 2 bad usage or bad input (scene
// errors with their JSON paths, unknown target / fault / profile); 3 target error (the target
// cannot start or failed to render, e.g. an unsupported feature, or with
// RASTERPROOF_VK_VALIDATION=1 a Vulkan validation-layer message); 130 interrupted.
// The profile: `target` (default) is the target's own report (the reference target: the
// `reference` profile); `spec` judges by the Vulkan spec's promises alone.
#include <unistd.h>

#include <chrono>
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "gate/pool.hpp"
#include "gate/report.hpp"
#include "gate/run_case.hpp"
#include "oracles/judge.hpp"
#include "oracles/profile.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "reports/case_artifacts.hpp"
#include "reports/html.hpp"
#include "reports/results.hpp"
#include "reports/summary.hpp"
#include "scene/features.hpp"
#include "scene/json.hpp"
#include "targets/target.hpp"

namespace rasterproof::cli {

namespace {

struct CheckOptions {
  std::vector<std::string> scenes, inject;
  std::string target = "reference", profile = "target", json, report, widths = "recorded";
  int show = 5;
  double timeout_s = 60;
};

using Clock = std::chrono::steady_clock;
bool g_progress_shown = false;  // a progress line is on the terminal (watch_judge)

void clear_progress() {
  if (g_progress_shown) std::cerr << "\r\033[K" << std::flush;
  g_progress_shown = false;
}

// One run of check: the target, the profile, and what each scene gave (the --json array and the
// results model the report is written from).
class Check {
 public:
  Check(const CheckOptions& o, targets::Target& t, oracles::PrecisionProfile p)
      : o_(o), tgt_(t), profile_(std::move(p)) {
    run_.suite = "check";
    run_.target = o.target;
    run_.target_name = t.name();
    run_.profile = profile_.name;
    run_.inject = o.inject;
    run_.command = "rasterproof check";
    for (const std::string& s : o.scenes) run_.command += " " + s;
    run_.command += " --target " + o.target;
    for (const std::string& f : o.inject) run_.command += " --inject " + f;
    if (o.profile != "target") run_.command += " --profile " + o.profile;
    if (o.widths != "recorded") run_.command += " --envelope-width " + o.widths;
  }

  // Loads, renders and judges one scene; JudgeStopped (a stop was asked for) passes through.
  void scene(const std::string& path);
  // --json and --report; the exit code so far.
  int finish();

 private:
  reports::CaseResult& add_case(const std::string& path, reports::Status st, const std::string& message) {
    reports::CaseResult c;
    c.name = c.path = path;
    c.status = st;
    c.message = message;
    c.attempts = 1;
    run_.cases.push_back(std::move(c));
    return run_.cases.back();
  }
  void target_error(const std::string& path, const std::string& status, reports::Status st, const std::string& msg) {
    std::cerr << "rasterproof check: " << path << ": target " << tgt_.name() << ": " << status << ": " << msg << "\n";
    worst_ = std::max(worst_, 3);
    report_.push_back({{"scene", path}, {"status", status}, {"error", msg}});
    add_case(path, st, msg);
  }
  bool render(const std::string& path, const scene::Scene& s, image::Framebuffer& target);
  void print(const std::string& path, const oracles::Verdict& v) const;
  void record(const std::string& path, const scene::Scene& s, const oracles::Verdict& v,
              const image::Framebuffer& target, const image::Framebuffer& reference);

  const CheckOptions& o_;
  targets::Target& tgt_;
  oracles::PrecisionProfile profile_;
  nlohmann::json report_ = nlohmann::json::array();
  reports::RunResults run_;
  int worst_ = 0;
};

// The target's image of the scene; false (recorded) when it skipped it or failed.
bool Check::render(const std::string& path, const scene::Scene& s, image::Framebuffer& target) {
  targets::RenderResult rr = tgt_.render(s);
  if (rr.status == targets::RenderStatus::skip) {
    std::cout << path << ": SKIP (target " << tgt_.name() << "): " << rr.message << "\n";
    report_.push_back({{"scene", path}, {"status", "skip"}, {"reason", rr.message}});
    add_case(path, reports::Status::skip, rr.message);
    return false;
  }
  if (!rr.ok()) {
    target_error(path, std::string(targets::to_string(rr.status)),
                 rr.status == targets::RenderStatus::timeout ? reports::Status::timeout : reports::Status::crash,
                 rr.message);
    return false;
  }
  target = std::move(rr.fb);
  // Any message about the target's API use (the validation layer with
  // RASTERPROOF_VK_VALIDATION=1) is a target error of this scene: the usage, not the rendering,
  // is wrong.
  if (const std::vector<std::string> msgs = tgt_.take_usage_messages(); !msgs.empty()) {
    target_error(path, "validation", reports::Status::crash,
                 std::to_string(msgs.size()) + " validation message(s), first: " + msgs.front());
    return false;
  }
  return true;
}

void Check::scene(const std::string& path) {
  scene::LoadResult r = scene::load_scene_file(path);
  if (!r.ok()) {
    for (const auto& d : r.errors) std::cerr << path << ": " << d.str() << "\n";
    worst_ = std::max(worst_, 2);
    report_.push_back({{"scene", path}, {"status", "bad_input"}, {"error", r.errors.front().str()}});
    add_case(path, reports::Status::fail, "bad scene: " + r.errors.front().str()).bad_input = true;
    return;
  }
  image::Framebuffer target, reference;
  try {
    if (!render(path, *r.scene, target)) return;
    reference = pipeline::render(*r.scene, pipeline::RenderOptions{});
  } catch (const std::exception& e) {
    target_error(path, "target_error", reports::Status::crash, e.what());
    return;
  }
  const oracles::Verdict v =
      oracles::judge(*r.scene, target, &reference, profile_,
                     o_.widths == "full" ? oracles::EnvelopeWidths::full : oracles::EnvelopeWidths::recorded);
  print(path, v);
  record(path, *r.scene, v, target, reference);
}

void Check::print(const std::string& path, const oracles::Verdict& v) const {
  clear_progress();
  std::cout << path << ": " << (v.clean() ? "PASS" : "FAIL") << " (profile " << v.profile << ", target " << tgt_.name();
  for (const auto& f : o_.inject) std::cout << " +" << f;
  std::cout << "): " << v.exact << " exact, " << v.permitted << " permitted, " << v.violation << " violation\n";
  std::cout << "  envelope: " << reports::tightness_line(v.covered, v.tight) << " (" << oracles::family_name(v.family)
            << ")\n";
  if (!v.unmodelled_draws.empty()) {
    std::cout << "  note: colour of draw(s)";
    for (int d : v.unmodelled_draws) std::cout << " " << d;
    std::cout << " bounded by the texel hull at some fragments (line fragments beyond their ends or"
                 " with clipped ends, or incomplete texture inputs)\n";
  }
  if (!v.format_bounded_draws.empty()) {
    std::cout << "  note: colour of draw(s)";
    for (int d : v.format_bounded_draws) std::cout << " " << d;
    std::cout << " bounded by the texture format's range only (anisotropic filtering is"
                 " implementation-dependent: textures.adoc, Texel Anisotropic Filtering)\n";
  }
  for (std::size_t k = 0; k < v.violations.size() && int(k) < o_.show; ++k) {
    const auto& x = v.violations[k];
    std::cout << "  (" << x.x << "," << x.y << ") " << oracles::reason_name(x.reason) << " draw " << x.draw
              << " primitive " << x.primitive << ": " << x.bound << "\n";
  }
  std::cout << std::flush;  // each scene's verdict as soon as it is known, also through a pipe
}

void Check::record(const std::string& path, const scene::Scene& s, const oracles::Verdict& v,
                   const image::Framebuffer& target, const image::Framebuffer& reference) {
  if (!v.clean()) worst_ = std::max(worst_, 1);
  nlohmann::json j = oracles::to_json(v);
  j["scene"] = path;
  j["target"] = tgt_.name();
  j["inject"] = o_.inject;
  j["status"] = v.clean() ? "pass" : "fail";
  report_.push_back(std::move(j));
  reports::CaseResult& c = add_case(path, reports::Status::pass, "");
  gate::record_verdict(v, 20, c);
  for (scene::Feature f : scene::features(s).list()) c.features.emplace_back(scene::to_string(f));
  if (!o_.report.empty())
    reports::write_case_artifacts(s, target, &reference, profile_, v,
                                  std::filesystem::path(o_.report) / "cases" / reports::case_slug(path));
}

int Check::finish() {
  if (run_.cases.size() > 1) reports::print_tightness(run_, std::cout);
  if (!o_.json.empty()) {
    std::ofstream out(o_.json);
    out << report_.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    if (!out) {
      std::cerr << "rasterproof check: cannot write " << o_.json << "\n";
      worst_ = std::max(worst_, 3);
    }
  }
  if (!o_.report.empty()) {
    gate::ReportOptions ro;
    ro.out = o_.report;
    ro.render = gate::ReportRender::none;  // every judged scene's folder is written by record()
    if (gate::write_report(run_, ro, std::cerr)) worst_ = std::max(worst_, 3);
  }
  // Bad input outranks a violation in the exit code only when nothing was judged wrong.
  return worst_ == 1 ? 1 : worst_;
}

// The progress line on a terminal (after a second of a scene), and the stop on a signal.
void watch_judge(const std::string& path, std::size_t k, std::size_t n) {
  const bool tty = ::isatty(2) != 0;
  const auto t0 = Clock::now();
  auto last = t0;
  oracles::set_judge_progress([=](std::uint32_t done, std::uint32_t rows) mutable {
    if (gate::stop_requested()) return false;
    const auto now = Clock::now();
    if (tty && now - t0 > std::chrono::seconds(1) && now - last > std::chrono::milliseconds(250)) {
      last = now;
      g_progress_shown = true;
      std::cerr << "\rrasterproof check: [" << k + 1 << "/" << n << "] " << path << ": judged " << done << " of "
                << rows << " rows " << std::flush;
    }
    return true;
  });
}

std::unique_ptr<targets::Target> make(const CheckOptions& o, int& exit_code) {
  targets::TargetOptions topt;
  for (const std::string& name : o.inject) {
    const auto f = pipeline::fault_from_name(name);
    if (!f) {
      std::cerr << "rasterproof check: unknown fault '" << name << "' (`rasterproof faults` lists them)\n";
      exit_code = 2;
      return nullptr;
    }
    topt.inject.add(*f);
  }
  topt.exec_timeout_s = o.timeout_s;
  std::string error;
  bool target_error = false;
  std::unique_ptr<targets::Target> tgt = targets::make_target(o.target, topt, error, &target_error);
  if (!tgt) {
    std::cerr << "rasterproof check: " << error << "\n";
    exit_code = target_error ? 3 : 2;
  }
  return tgt;
}

}  // namespace

void register_check(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand("check", "Render scenes on a target and judge every pixel");
  sub->add_option("scenes", o->scenes, "Scene files (JSON)")->required();
  sub->add_option("--target", o->target, "Target to judge: reference, vulkan[:NAME], exec:COMMAND")
      ->capture_default_str();
  sub->add_option("--inject", o->inject, "Switch on a fault of the reference target (repeatable; `rasterproof faults`)")
      ->allow_extra_args(false);
  sub->add_option("--profile", o->profile, "Precision profile: target (the target's own), spec or reference")
      ->capture_default_str();
  sub->add_option("--json", o->json, "Write the verdicts and statistics as JSON to this file");
  sub->add_option("--show", o->show, "Violations to print per scene")->capture_default_str();
  sub->add_option("--timeout", o->timeout_s,
                  "Seconds an exec target may take for a scene, reading its outputs included")
      ->check(seconds_limit())
      ->capture_default_str();
  sub->add_option("--report", o->report, "Write the HTML report into this folder (DIR/index.html; docs/reports.md)");
  sub->add_option("--envelope-width", o->widths,
                  "Widths of the tightness statistic: recorded (the judge's own) or full (every pixel's envelope "
                  "evaluated; slower)")
      ->check(CLI::IsMember({"recorded", "full"}))
      ->capture_default_str();
  sub->callback([o, &exit_code] {
    std::unique_ptr<targets::Target> tgt = make(*o, exit_code);
    if (!tgt) return;
    oracles::PrecisionProfile profile;
    if (o->profile == "target") {
      profile = tgt->profile();
    } else if (!oracles::profile_by_name(o->profile, pipeline::kDefaultSubpixelBits, profile)) {
      std::cerr << "rasterproof check: unknown profile '" << o->profile << "' (available: target, spec, reference)\n";
      exit_code = 2;
      return;
    }
    Check check(*o, *tgt, profile);
    gate::install_stop_handlers();
    std::size_t done = 0;
    for (; done < o->scenes.size() && !gate::stop_requested(); ++done) {
      watch_judge(o->scenes[done], done, o->scenes.size());
      try {
        check.scene(o->scenes[done]);
      } catch (const oracles::JudgeStopped&) {
        break;
      }
    }
    oracles::set_judge_progress({});
    clear_progress();
    const int rc = check.finish();
    if (done < o->scenes.size()) {
      std::cerr << "rasterproof check: interrupted after " << done << " of " << o->scenes.size()
                << " scene(s); what was judged is written\n";
      exit_code = 130;
      return;
    }
    exit_code = rc;
  });
}

}  // namespace rasterproof::cli
