// `rasterproof check SCENE... --target T [--inject F]... [--profile P] [--json FILE] [--report DIR]
// [--timeout S] [--envelope-width recorded|full]`: render each scene on a target, judge it
// against the oracles' envelope, print a summary per scene (pixels exact / permitted / violation,
// the envelope's tightness, the first violations with their reason, draw and primitive), with
// several scenes the tightness over all of them per family, with --report the HTML report too
// (docs/reports.md). --envelope-width full evaluates every pixel's envelope for the widths
// (oracles::EnvelopeWidths; docs/oracles.md, "Envelope width").
// A scene that is bad input is reported and the others are still judged. On a target that
// batches (the Vulkan target, Target::batches) up to kBatchScenes scenes go into one render_many
// submission, rendered on a second thread while the judge works on the batch before; any other
// target renders one scene at a time, each when the judge comes to it. Verdicts are printed in
// the command line's order. A batch whose render had a target error or a validation message is
// rendered again scene by scene, so that each scene gets its own error. The reference target
// without --inject renders each scene once: its image is the reference
// (Target::image_is_reference).
// On a terminal a progress line follows a long run. SIGINT or SIGTERM stops it cleanly: the
// scenes judged so far are written to --json and --report, and the exit code is 130. The stop
// waits for the render in progress; a second signal exits at once (130, nothing written).
// Exit codes (README.md, exit codes): 0 every scene clean; 1 a violation; 2 bad usage or bad
// input (scene errors with their JSON paths, unknown target / fault / profile); 3 target error
// (the target cannot start or failed to render, e.g. an unsupported feature, or with
// RASTERPROOF_VK_VALIDATION=1 a Vulkan validation-layer message); 130 interrupted.
// The profile: `target` (default) is the target's own report (the reference target: the
// `reference` profile); `spec` judges by the Vulkan spec's promises alone.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <fstream>
#include <future>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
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

// At most this many scenes, and (past the first) at most kBatchPixels pixels, go to a target
// that batches in one render_many call; check renders the next batch while it judges this one.
// Any other target gets batches of one scene.
constexpr std::size_t kBatchScenes = 16;
constexpr std::size_t kBatchPixels = std::size_t(1) << 22;

// What the target gave for one scene: its result and the usage messages about that render, or
// what it threw.
struct Rendered {
  targets::RenderResult rr;
  std::vector<std::string> messages;
  std::optional<std::string> thrown;
};

// Scene files [begin, begin + loaded.size()) of the command line: what loading each gave, the
// scenes that loaded (moved out, in order; slot[k] is file k's index among them, or -1) and,
// once the render job has run, the target's result for each of them.
struct Batch {
  std::size_t begin = 0;
  std::vector<scene::LoadResult> loaded;
  std::vector<int> slot;
  std::vector<scene::Scene> scenes;
  std::vector<Rendered> rendered;
};

// Renders a batch's scenes on the target (the render job; while it runs, no other thread uses
// the target). A batch of many that had a target error, threw, or left usage messages is
// rendered again scene by scene, each render with its own messages, as a single render would
// have had them.
void render_batch(targets::Target& t, Batch& b) {
  b.rendered.assign(b.scenes.size(), {});
  if (b.scenes.size() > 1) {
    try {
      std::vector<targets::RenderResult> rr = t.render_many(b.scenes);
      const bool each_its_own = rr.size() == b.scenes.size() && t.take_usage_messages().empty() &&
                                std::all_of(rr.begin(), rr.end(), [](const targets::RenderResult& r) {
                                  return r.ok() || r.status == targets::RenderStatus::skip;
                                });
      if (each_its_own) {
        for (std::size_t i = 0; i < rr.size(); ++i) b.rendered[i].rr = std::move(rr[i]);
        return;
      }
    } catch (const std::exception&) {
      // rendered again one by one below, where each scene gets its own error
    }
  }
  for (std::size_t i = 0; i < b.scenes.size(); ++i) {
    Rendered& r = b.rendered[i];
    try {
      r.rr = t.render(b.scenes[i]);
      r.messages = t.take_usage_messages();
    } catch (const std::exception& e) {
      r.thrown = e.what();
    }
  }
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

  // Loads, renders and judges every scene, in order, until a stop is asked for; the number of
  // scenes judged.
  std::size_t run();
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
  // The scene files from `begin` on that make the next batch, loaded.
  Batch load(std::size_t begin) const;
  // Judges file k of a rendered batch (JudgeStopped, a stop asked for, passes through).
  void scene(Batch& b, std::size_t k);
  bool rendered(const std::string& path, Rendered& r);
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

Batch Check::load(std::size_t begin) const {
  Batch b;
  b.begin = begin;
  const std::size_t max_scenes = tgt_.batches() ? kBatchScenes : 1;
  std::size_t pixels = 0;
  for (std::size_t i = begin; i < o_.scenes.size() && b.scenes.size() < max_scenes && pixels < kBatchPixels; ++i) {
    scene::LoadResult r = scene::load_scene_file(o_.scenes[i]);
    if (r.ok()) {
      b.slot.push_back(int(b.scenes.size()));
      pixels += std::size_t(r.scene->framebuffer.width) * r.scene->framebuffer.height;
      b.scenes.push_back(std::move(*r.scene));
      r.scene.reset();
    } else {
      b.slot.push_back(-1);
    }
    b.loaded.push_back(std::move(r));
  }
  return b;
}

// The target's image of a scene; false (recorded) when it skipped it, failed, or threw.
bool Check::rendered(const std::string& path, Rendered& r) {
  if (r.thrown) {
    target_error(path, "target_error", reports::Status::crash, *r.thrown);
    return false;
  }
  targets::RenderResult& rr = r.rr;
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
  // Any message about the target's API use (the validation layer with
  // RASTERPROOF_VK_VALIDATION=1) is a target error of this scene: the usage, not the rendering,
  // is wrong.
  if (!r.messages.empty()) {
    target_error(path, "validation", reports::Status::crash,
                 std::to_string(r.messages.size()) + " validation message(s), first: " + r.messages.front());
    return false;
  }
  return true;
}

void Check::scene(Batch& b, std::size_t k) {
  const std::string& path = o_.scenes[b.begin + k];
  const scene::LoadResult& r = b.loaded[k];
  if (b.slot[k] < 0) {
    for (const auto& d : r.errors) std::cerr << path << ": " << d.str() << "\n";
    worst_ = std::max(worst_, 2);
    report_.push_back({{"scene", path}, {"status", "bad_input"}, {"error", r.errors.front().str()}});
    add_case(path, reports::Status::fail, "bad scene: " + r.errors.front().str()).bad_input = true;
    return;
  }
  const scene::Scene& s = b.scenes[std::size_t(b.slot[k])];
  Rendered& rd = b.rendered[std::size_t(b.slot[k])];
  if (!rendered(path, rd)) return;
  const image::Framebuffer& target = rd.rr.fb;
  image::Framebuffer reference;
  if (!tgt_.image_is_reference()) {
    try {
      reference = pipeline::render(s, pipeline::RenderOptions{});
    } catch (const std::exception& e) {
      target_error(path, "target_error", reports::Status::crash, e.what());
      return;
    }
  }
  const image::Framebuffer& ref = tgt_.image_is_reference() ? target : reference;
  const oracles::Verdict v =
      oracles::judge(s, target, &ref, profile_,
                     o_.widths == "full" ? oracles::EnvelopeWidths::full : oracles::EnvelopeWidths::recorded);
  print(path, v);
  record(path, s, v, target, ref);
}

void Check::print(const std::string& path, const oracles::Verdict& v) const {
  clear_progress();
  std::cout << path << ": " << (v.clean() ? "PASS" : "FAIL") << " (profile " << v.profile << ", target " << tgt_.name();
  for (const auto& f : o_.inject) std::cout << " +" << f;
  std::cout << "): " << v.exact << " exact, " << v.permitted << " permitted, " << v.violation << " violation\n";
  std::cout << "  envelope: " << reports::tightness_line(v.covered, v.tight) << " (" << oracles::family_name(v.family)
            << ")";
  if (v.unmeasured)
    std::cout << "; " << v.unmeasured << " pixels decided as an instance, width not measured (--envelope-width full)";
  std::cout << "\n";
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

std::size_t Check::run() {
  const std::size_t n = o_.scenes.size();
  // A target that batches renders on a second thread, a batch ahead of the judge; any other
  // renders each scene when the judge needs it, on this thread (deferred): a hand-over between
  // threads for every scene costs more than the overlap saves.
  const std::launch policy = tgt_.batches() ? std::launch::async : std::launch::deferred;
  const auto start = [this, policy](Batch& b) { return std::async(policy, [this, &b] { render_batch(tgt_, b); }); };
  std::size_t done = 0;
  if (n == 0 || gate::stop_requested()) return done;
  std::unique_ptr<Batch> cur = std::make_unique<Batch>(load(0));
  std::future<void> cur_render = start(*cur);
  for (;;) {
    // The next batch is loaded while this one renders, and rendered while this one is judged;
    // a return waits for a render still running (the future's destructor; a deferred one never
    // starts).
    std::unique_ptr<Batch> next;
    const std::size_t next_begin = cur->begin + cur->loaded.size();
    if (next_begin < n && !gate::stop_requested()) next = std::make_unique<Batch>(load(next_begin));
    cur_render.get();
    std::future<void> next_render;
    if (next && !gate::stop_requested()) next_render = start(*next);
    for (std::size_t k = 0; k < cur->loaded.size(); ++k) {
      if (gate::stop_requested()) return done;
      watch_judge(o_.scenes[cur->begin + k], cur->begin + k, n);
      try {
        scene(*cur, k);
      } catch (const oracles::JudgeStopped&) {
        return done;
      }
      ++done;
    }
    if (!next_render.valid()) return done;
    cur = std::move(next);
    cur_render = std::move(next_render);
  }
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
  sub->add_option("--target", o->target, "Target to judge: reference, vulkan[:NAME], gl[:DRIVER], exec:COMMAND")
      ->capture_default_str();
  sub->add_option("--inject", o->inject, "Switch on a fault of the reference target (repeatable; `rasterproof faults`)")
      ->allow_extra_args(false);
  sub->add_option("--profile", o->profile,
                  "Precision profile: target (the target's own), reference, or spec with tightenings (spec+binary32, "
                  "spec+triangulated, spec+binary32+triangulated: docs/tolerances.md)")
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
      std::cerr << "rasterproof check: unknown profile '" << o->profile
                << "' (available: target, reference, spec[+binary32][+triangulated])\n";
      exit_code = 2;
      return;
    }
    Check check(*o, *tgt, profile);
    gate::install_stop_handlers();
    const std::size_t done = check.run();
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
