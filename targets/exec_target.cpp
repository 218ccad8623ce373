#include "targets/exec_target.hpp"

#include "scene/utf8.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "scene/json.hpp"
#include "targets/spawn_attributes.hpp"

extern char** environ;

namespace rasterproof::targets {

namespace fs = std::filesystem;

namespace {

void append_tail(std::string& s, const char* p, std::size_t n, std::size_t keep) {
  s.append(p, n);
  if (s.size() > 2 * keep) s.erase(0, s.size() - keep);
}

struct TempDir {
  fs::path path;
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/rasterproof-exec-XXXXXX";
    if (mkdtemp(tmpl.data())) path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

const char* snap_name(oracles::SnapRounding s) {
  return s == oracles::SnapRounding::nearest_even ? "nearest_even" : "either";
}
const char* ties_name(oracles::TieRule t) {
  return t == oracles::TieRule::top_left ? "top_left" : "shared_exactly_once";
}
const char* unorm_name(oracles::UnormRounding u) {
  return u == oracles::UnormRounding::nearest ? "nearest" : "either_neighbour";
}
const char* positions_name(oracles::InterpolationPositions p) {
  return p == oracles::InterpolationPositions::snapped ? "snapped" : "snapped_or_unsnapped";
}

}  // namespace

ProcessResult run_process(const std::string& command, const std::vector<std::string>& args, double timeout_s) {
  ProcessResult r;
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0) {
    r.error = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  if (pipe(err_pipe) != 0) {
    r.error = std::string("pipe: ") + std::strerror(errno);
    close(out_pipe[0]);
    close(out_pipe[1]);
    return r;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, out_pipe[1]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[1]);
  posix_spawnattr_t attr;
  init_child_spawn_attributes(attr);
  std::vector<std::string> argv_s = {"/bin/sh", "-c", "exec " + command + " \"$@\"", "sh"};
  for (const auto& a : args) argv_s.push_back(a);
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/bin/sh", &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    r.error = std::string("posix_spawn: ") + std::strerror(rc);
    close(out_pipe[0]);
    close(err_pipe[0]);
    return r;
  }
  r.started = true;
  add_child_group(pid);
  fcntl(out_pipe[0], F_SETFL, O_NONBLOCK);
  fcntl(err_pipe[0], F_SETFL, O_NONBLOCK);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long long>(timeout_s * 1e6));
  bool out_open = true, err_open = true, exited = false;
  int status = 0;
  char buf[8192];
  auto drain = [&](int fd, bool& open, bool is_out) {
    for (;;) {
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n > 0) {
        if (is_out) {
          if (r.out.size() < (64u << 20)) r.out.append(buf, std::size_t(n));
        } else {
          append_tail(r.err_tail, buf, std::size_t(n), kStderrTail);
        }
        continue;
      }
      if (n == 0) open = false;
      break;  // EAGAIN or error
    }
  };
  while (!exited || out_open || err_open) {
    if (!exited) {
      const pid_t w = waitpid(pid, &status, WNOHANG);
      if (w == pid) {
        exited = true;
        // Children left behind would keep the pipes open: end the whole group.
        kill(-pid, SIGKILL);
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (!exited && now >= deadline) {
      r.timed_out = true;
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      exited = true;
    }
    if (exited && !out_open && !err_open) break;
    pollfd p[2];
    int np = 0;
    if (out_open) p[np++] = {out_pipe[0], POLLIN, 0};
    if (err_open) p[np++] = {err_pipe[0], POLLIN, 0};
    const int wait_ms = exited ? 100 : 20;
    if (np > 0)
      poll(p, nfds_t(np), wait_ms);
    else
      usleep(wait_ms * 1000);
    if (out_open) drain(out_pipe[0], out_open, true);
    if (err_open) drain(err_pipe[0], err_open, false);
    if (exited && (out_open || err_open) && std::chrono::steady_clock::now() > deadline + std::chrono::seconds(1))
      break;  // a descendant escaped the group and holds a pipe
  }
  remove_child_group(pid);
  close(out_pipe[0]);
  close(err_pipe[0]);
  if (r.err_tail.size() > kStderrTail) r.err_tail.erase(0, r.err_tail.size() - kStderrTail);
  r.err_tail = valid_utf8(r.err_tail);  // a tail may start inside a character; a program may write any bytes
  if (!r.timed_out) {
    if (WIFEXITED(status))
      r.exit_code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status))
      r.signal = WTERMSIG(status);
  }
  return r;
}

std::string describe_json(const std::string& name, const oracles::PrecisionProfile& p,
                          const scene::FeatureSet& features) {
  nlohmann::json j;
  j["rasterproof_exec"] = 1;
  j["name"] = name;
  j["profile"] = {
      {"name", p.name},
      {"subpixel_bits", p.subpixel_bits},
      {"snap", snap_name(p.snap)},
      {"ties", ties_name(p.ties)},
      {"unorm", unorm_name(p.unorm)},
      {"positions", positions_name(p.positions)},
      {"provoking_first", p.provoking_first},
      {"depth_bias_exact", p.depth_bias_exact},
      {"depth_bias_slope_exact", p.depth_bias_slope_exact},
      {"depth_clamps_out_of_range", p.depth_clamps_out_of_range},
      {"attribute_rounds_to_float", p.attribute_rounds_to_float},
      {"arithmetic", p.float_op_error <= 0x1p-24 ? "binary32" : "spec"},
      {"coverage", p.coverage_rel_error > 0 ? "float" : "fixed_point"},
      {"clip_epsilon", p.clip_epsilon},
      {"clipped_polygons",
       p.clipped_polygons == oracles::ClippedPolygonValues::triangulated ? "triangulated" : "any_convex_combination"}};
  nlohmann::json f = nlohmann::json::array();
  for (scene::Feature x : features.list()) f.push_back(std::string(scene::to_string(x)));
  j["features"] = f;
  return j.dump(2);
}

bool parse_describe(const std::string& text, Description& out, std::string& error) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    error = std::string("describe: not JSON: ") + e.what();
    return false;
  }
  if (!j.is_object() || !j.contains("rasterproof_exec") || j["rasterproof_exec"] != 1) {
    error = "describe: expected an object with \"rasterproof_exec\": 1";
    return false;
  }
  try {
    out.name = j.value("name", std::string("exec"));
    int bits = 8;
    const nlohmann::json prof = j.value("profile", nlohmann::json::object());
    if (!prof.is_object()) throw std::runtime_error("/profile: expected an object");
    if (prof.contains("subpixel_bits")) bits = prof["subpixel_bits"].get<int>();
    if (bits < 1 || bits > 16) throw std::runtime_error("/profile/subpixel_bits: expected 1..16");
    oracles::PrecisionProfile p = oracles::spec_profile(bits);
    p.name = out.name;
    bool binary32 = false, float_coverage = false;
    for (auto it = prof.begin(); it != prof.end(); ++it) {
      const std::string& k = it.key();
      const nlohmann::json& v = it.value();
      auto pick = [&](auto& field, std::initializer_list<std::pair<const char*, std::decay_t<decltype(field)>>> m) {
        const std::string s = v.get<std::string>();
        for (const auto& [n, val] : m)
          if (s == n) {
            field = val;
            return;
          }
        throw std::runtime_error("/profile/" + k + ": unknown value '" + s + "'");
      };
      using namespace oracles;
      if (k == "subpixel_bits")
        continue;
      else if (k == "name")
        p.name = v.get<std::string>();
      else if (k == "snap")
        pick(p.snap, {{"either", SnapRounding::either}, {"nearest_even", SnapRounding::nearest_even}});
      else if (k == "ties")
        pick(p.ties, {{"shared_exactly_once", TieRule::shared_exactly_once}, {"top_left", TieRule::top_left}});
      else if (k == "unorm")
        pick(p.unorm, {{"either_neighbour", UnormRounding::either_neighbour}, {"nearest", UnormRounding::nearest}});
      else if (k == "positions")
        pick(p.positions, {{"snapped_or_unsnapped", InterpolationPositions::snapped_or_unsnapped},
                           {"snapped", InterpolationPositions::snapped}});
      else if (k == "provoking_first")
        p.provoking_first = v.get<bool>();
      else if (k == "depth_bias_exact")
        p.depth_bias_exact = v.get<bool>();
      else if (k == "depth_bias_slope_exact")
        p.depth_bias_slope_exact = v.get<bool>();
      else if (k == "depth_clamps_out_of_range")
        p.depth_clamps_out_of_range = v.get<bool>();
      else if (k == "attribute_rounds_to_float")
        p.attribute_rounds_to_float = v.get<bool>();
      else if (k == "arithmetic")  // the fixed-function arithmetic: the spec's bound, or binary32
        pick(binary32, {{"spec", false}, {"binary32", true}});
      else if (k == "clip_epsilon") {  // clips only beyond the volume by this much of w
        p.clip_epsilon = v.get<double>();
        if (!(p.clip_epsilon >= 0 && p.clip_epsilon <= 0.5))
          throw std::runtime_error("/profile/clip_epsilon: expected 0..0.5 (a fraction of w)");
      } else if (k == "clipped_polygons")  // any convex combination (the spec), or drawn as triangles
        pick(p.clipped_polygons, {{"any_convex_combination", ClippedPolygonValues::any_convex_combination},
                                  {"triangulated", ClippedPolygonValues::triangulated}});
      else if (k == "coverage")  // fixed-point coverage on snapped positions, or float on unsnapped
        pick(float_coverage, {{"fixed_point", false}, {"float", true}});
      else
        throw std::runtime_error("/profile/" + k + ": unknown key");
    }
    if (binary32) {
      const std::string name = p.name;
      p = oracles::with_binary32(p);
      p.name = name;
    }
    if (float_coverage) {
      // No grid of its own: 16 bits either way, and the edge functions' float error
      // (PrecisionProfile::coverage_rel_error).
      if (!prof.contains("subpixel_bits")) p.subpixel_bits = 16;
      p.snap = oracles::SnapRounding::either;
      p.coverage_rel_error = 16 * p.float_op_error;
    }
    out.profile = p;
    out.features = scene::FeatureSet{};
    const nlohmann::json feats = j.value("features", nlohmann::json::array());
    if (!feats.is_array()) throw std::runtime_error("/features: expected an array of feature names");
    for (const auto& f : feats) {
      const std::string n = f.get<std::string>();
      if (n == "all") {
        out.features |= all_features();
        continue;
      }
      const auto feat = feature_from_name(n);
      if (!feat) throw std::runtime_error("/features: unknown feature '" + n + "'");
      out.features.add(*feat);
    }
  } catch (const std::exception& e) {
    error = std::string("describe: ") + e.what();
    return false;
  }
  return true;
}

std::unique_ptr<ExecTarget> make_exec_target(const ExecOptions& opt, std::string& error) {
  const ProcessResult p = run_process(opt.command, {"describe"}, opt.timeout_s);
  if (!p.started) {
    error = "exec: " + p.error;
    return nullptr;
  }
  if (p.timed_out) {
    error = "exec: '" + opt.command + " describe' timed out";
    return nullptr;
  }
  if (p.exit_code != 0) {
    error = "exec: '" + opt.command + " describe' failed (" +
            (p.signal ? "signal " + std::to_string(p.signal) : "exit " + std::to_string(p.exit_code)) +
            "): " + p.err_tail;
    return nullptr;
  }
  Description d;
  if (!parse_describe(p.out, d, error)) return nullptr;
  return std::make_unique<ExecTarget>(opt, std::move(d));
}

RenderResult ExecTarget::render(const scene::Scene& s) {
  RenderResult r;
  if (auto why = unsupported(s)) {
    r.status = RenderStatus::skip;
    r.message = *why;
    return r;
  }
  TempDir tmp;
  if (tmp.path.empty()) {
    r.status = RenderStatus::target_error;
    r.message = "cannot create a temporary folder";
    return r;
  }
  // The scene, with texture files made absolute (the program reads it from elsewhere).
  scene::Scene copy = s;
  for (auto& [name, t] : copy.textures)
    if (auto* f = std::get_if<scene::TexelFile>(&t.source))
      if (fs::path(f->path).is_relative()) f->path = (fs::path(s.base_dir) / f->path).lexically_normal().string();
  const fs::path scene_path = tmp.path / "scene.json";
  const fs::path out = tmp.path / "out";
  std::error_code ec;
  fs::create_directory(out, ec);
  try {
    scene::save_scene_file(copy, scene_path);
  } catch (const std::exception& e) {
    r.status = RenderStatus::target_error;
    r.message = e.what();
    return r;
  }
  const ProcessResult p = run_process(opt_.command, {"render", scene_path.string(), out.string()}, opt_.timeout_s);
  if (!p.started) {
    r.status = RenderStatus::target_error;
    r.message = p.error;
    return r;
  }
  if (p.timed_out) {
    r.status = RenderStatus::timeout;
    r.message = "no result within " + std::to_string(opt_.timeout_s) + " s; stderr: " + p.err_tail;
    return r;
  }
  if (p.signal) {
    r.status = RenderStatus::crash;
    r.message =
        "killed by signal " + std::to_string(p.signal) + " (" + strsignal(p.signal) + "); stderr: " + p.err_tail;
    return r;
  }
  if (p.exit_code == kExecSkipStatus) {
    r.status = RenderStatus::skip;
    r.message = p.err_tail.empty() ? "the program skipped the scene" : p.err_tail;
    while (!r.message.empty() && (r.message.back() == '\n' || r.message.back() == '\r')) r.message.pop_back();
    return r;
  }
  if (p.exit_code != 0) {
    r.status = RenderStatus::crash;
    r.message = "exit status " + std::to_string(p.exit_code) + "; stderr: " + p.err_tail;
    return r;
  }
  image::Framebuffer fb = image::Framebuffer::cleared(s.framebuffer);
  const bool f32 = s.framebuffer.color == scene::ColorFormat::rgba32f;
  const fs::path color = out / (f32 ? "color.exr" : "color.png");
  try {
    if (!fs::exists(color)) throw image::ImageError("no " + color.filename().string() + " written");
    image::read_color_into(fb, color);
    if (fb.depth_format != scene::DepthFormat::none) {
      if (fs::exists(out / "depth.exr"))
        image::read_depth_into(fb, out / "depth.exr");
      else {
        fb.depth_format = scene::DepthFormat::none;  // the program did not report depth
        fb.depth.clear();
      }
    }
    if (fb.has_stencil) {
      if (fs::exists(out / "stencil.png"))
        image::read_stencil_into(fb, out / "stencil.png");
      else {
        fb.has_stencil = false;
        fb.stencil.clear();
      }
    }
  } catch (const std::exception& e) {
    r.status = RenderStatus::crash;
    r.message = std::string("bad output: ") + e.what();
    if (!p.err_tail.empty()) r.message += "; stderr: " + p.err_tail;
    return r;
  }
  r.fb = std::move(fb);
  return r;
}

}  // namespace rasterproof::targets
