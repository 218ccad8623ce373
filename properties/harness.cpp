#include "properties/harness.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include <rapidcheck/detail/Results.h>

#include "fuzz/reduce.hpp"
#include "scene/json.hpp"

namespace rasterproof::properties {

namespace {
struct State {
  std::unique_ptr<targets::Target> target;
  std::string error;
  bool made = false;
  std::map<std::string, scene::Scene> current, last_failed;
  std::string running;
  // The running property's cases: evaluated, and discarded because the target skips the scene
  // (with the last skip's message).
  int invocations = 0, skips = 0;
  std::string last_skip;
};
State& state() {
  static State s;
  return s;
}
}  // namespace

std::string target_spelling() {
  const char* t = std::getenv("RASTERPROOF_TARGET");
  return t && *t ? t : "reference";
}

targets::Target* target_under_test(std::string* why_not) {
  State& st = state();
  if (!st.made) {
    st.made = true;
    pipeline::FaultSet faults;
    if (const char* inj = std::getenv("RASTERPROOF_INJECT"); inj && *inj) {
      std::stringstream ss(inj);
      std::string name;
      while (std::getline(ss, name, ',')) {
        if (auto f = pipeline::fault_from_name(name))
          faults.add(*f);
        else
          st.error = "unknown fault \"" + name + "\" in RASTERPROOF_INJECT";
      }
    }
    if (st.error.empty()) st.target = targets::make_target(target_spelling(), faults, st.error);
  }
  if (!st.target && why_not) *why_not = st.error;
  return st.target.get();
}

image::Framebuffer render_case(targets::Target& t, const scene::Scene& s) {
  targets::RenderResult r = t.render(s);
  if (r.status == targets::RenderStatus::skip) {
    ++state().skips;
    state().last_skip = r.message;
    RC_DISCARD("target skips the scene: " + r.message);
  }
  if (!r.ok())
    RC_FAIL("target " + t.name() + " failed to render (" + std::string(targets::to_string(r.status)) +
            "): " + r.message);
  return std::move(r.fb);
}

void record_case(const std::string& property, const scene::Scene& s) { state().current[property] = s; }

std::string counterexample_path(const std::string& property, const std::string& target) {
  const char* dir = std::getenv("RASTERPROOF_PROPERTY_OUT");
  std::filesystem::path d =
      dir && *dir ? dir : (std::filesystem::temp_directory_path() / "rasterproof-counterexamples");
  // The target's name as a file name (vulkan:llvmpipe (LLVM 15.0.6, 256 bits) -> vulkan-llvmpipe-LLVM-15.0.6-256-bits).
  std::string t;
  for (const char c : target) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_';
    if (keep)
      t += c;
    else if (!t.empty() && t.back() != '-')
      t += '-';
  }
  while (!t.empty() && t.back() == '-') t.pop_back();
  // The run's time (UTC) and process, then a count: a later run, or another target's, never
  // overwrites an earlier counterexample.
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  const std::string stem = property + "--" + (t.empty() ? "target" : t) + "--" + stamp + "-" + std::to_string(getpid());
  std::error_code ec;
  for (int n = 0;; ++n) {
    const std::filesystem::path f = d / (stem + (n ? "-" + std::to_string(n) : "") + ".json");
    if (!std::filesystem::exists(f, ec)) return f.string();
  }
}

RunResult run_property(const Property& p, targets::Target& t, int cases) {
  State& st = state();
  st.current.erase(p.name);
  st.last_failed.erase(p.name);
  st.invocations = st.skips = 0;
  st.last_skip.clear();
  auto testable = [&p, &t, &st] {
    ++st.invocations;
    try {
      p.check(t);
    } catch (const rc::detail::CaseResult& r) {
      if (r.type == rc::detail::CaseResult::Type::Failure && st.current.count(p.name))
        st.last_failed[p.name] = st.current[p.name];
      throw;
    } catch (...) {
      if (st.current.count(p.name)) st.last_failed[p.name] = st.current[p.name];
      throw;
    }
  };
  rc::detail::TestMetadata meta;
  meta.id = "property/" + p.name;
  meta.description = p.name;
  rc::detail::TestParams params = rc::detail::configuration().testParams;
  params.maxSuccess = std::max(params.maxSuccess, cases);
  // Shrinking follows RapidCheck's configuration (RC_PARAMS=noshrink=1 reports the first failing
  // case as generated: shrinking on lavapipe can take many minutes).
  const auto result = rc::detail::checkTestable(testable, meta, params);
  RunResult out;
  if (result.template is<rc::detail::SuccessResult>()) {
    const auto& success = result.template get<rc::detail::SuccessResult>();
    out.cases = success.numSuccess;
    // Tagged cases (e.g. the differential property's known failures of a target), with counts.
    for (const auto& [tags, count] : success.distribution) {
      if (tags.empty()) continue;
      std::cout << "  " << count << " of " << out.cases << " cases tagged:";
      for (const std::string& tag : tags) std::cout << " " << tag;
      std::cout << "\n";
    }
    return out;
  }
  // RapidCheck gave up, and every case it discarded was a scene the target skips (a feature it
  // lacks): the property does not apply to this target.
  if (result.template is<rc::detail::GaveUpResult>()) {
    const int ok = result.template get<rc::detail::GaveUpResult>().numSuccess;
    const int discarded = st.invocations - ok;
    if (st.skips > 0 && st.skips == discarded) {
      out.skipped = true;
      out.cases = ok;
      out.message = std::to_string(st.skips) + " of " + std::to_string(st.invocations) +
                    " generated scenes need features the target lacks (" + st.last_skip + "); " + std::to_string(ok) +
                    " cases ran";
      return out;
    }
  }
  out.passed = false;
  std::ostringstream ss;
  rc::detail::printResultMessage(result, ss);
  if (st.last_failed.count(p.name)) {
    const std::string path = counterexample_path(p.name, t.name());
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
    try {
      scene::Scene cx = st.last_failed[p.name];
      if (p.still_fails) {
        fuzz::ReduceStats rs;
        cx = fuzz::reduce_scene(
            cx, [&](const scene::Scene& c) { return p.still_fails(t, c); }, {}, &rs);
        ss << "\nreduced after shrinking: " << fuzz::scene_size(cx).str() << " (" << rs.tests << " tests)";
      }
      cx.name = "counterexample-" + p.name;
      scene::save_scene_file(cx, path);
      ss << "\ncounterexample scene: " << path << " (rasterproof render/check " << path << " --target " << t.name()
         << ")";
    } catch (const std::exception& e) {
      ss << "\ncould not write the counterexample: " << e.what();
    }
  }
  out.message = ss.str();
  if (result.template is<rc::detail::FailureResult>())
    out.cases = result.template get<rc::detail::FailureResult>().numSuccess;
  return out;
}

std::array<int, 4> rgba8_at(const image::Framebuffer& fb, std::uint32_t x, std::uint32_t y) {
  if (fb.color_format == scene::ColorFormat::rgba8) {
    const std::size_t i = fb.index(x, y) * 4;
    return {fb.color8[i], fb.color8[i + 1], fb.color8[i + 2], fb.color8[i + 3]};
  }
  const scene::Vec4 c = fb.color(x, y);
  std::array<int, 4> r{};
  for (int k = 0; k < 4; ++k) r[k] = int(image::float_to_unorm(c[k], 8));
  return r;
}

const Property* find_property(const std::string& name) {
  for (const Property& p : all_properties())
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace rasterproof::properties
