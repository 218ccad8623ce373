#include "bench/lib/runner.hpp"

#include <malloc.h>
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "bench/lib/bench_html.hpp"
#include "bench/lib/svg_plot.hpp"

namespace rasterproof::bench {

namespace {

std::string today() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M UTC", &tm);
  return b;
}

std::string machine() {
  utsname u{};
  uname(&u);
  return std::string(u.sysname) + " " + u.release + " " + u.machine + ", " +
         std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  if (!f.good()) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

Run run_bench(const Options& o, const std::vector<std::string>& only, std::ostream& log) {
  // Keep every allocation in the heap, as judge_bench does (docs/decisions.md, "Benchmarks keep
  // allocations in the heap"): a 1080p framebuffer served from fresh pages each render would
  // time the allocator's state (measured: lavapipe's 1080p render 50 ms instead of 7 ms).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  for (const auto& id : only) {
    bool known = false;
    for (const auto& e : experiments()) known = known || e.id == id;
    if (!known) {
      std::string names;
      for (const auto& e : experiments()) names += (names.empty() ? "" : ", ") + e.id;
      throw std::invalid_argument("unknown bench section '" + id + "' (known: " + names + ")");
    }
  }
  Run r;
  r.quick = o.quick, r.date = today(), r.machine = machine();
  const auto start = std::chrono::steady_clock::now();
  for (const auto& e : experiments()) {
    if (!only.empty() && std::find(only.begin(), only.end(), e.id) == only.end()) continue;
    if (o.stopped && o.stopped()) {
      r.interrupted = true;
      log << "bench: stopped; writing the " << r.sections.size() << " sections measured\n";
      break;
    }
    log << "bench: " << e.id << " (" << e.title << ") ..." << std::flush;
    const auto t0 = std::chrono::steady_clock::now();
    Section s = e.run(o);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log << " " << format_number(secs) << " s" << (s.skipped.empty() ? "" : " (not measured: " + s.skipped + ")")
        << "\n";
    r.sections.push_back(std::move(s));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void write_run(const Run& r, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  const std::filesystem::path d(dir);
  write_file(d / "bench.json", to_json(r).dump(1) + "\n");
  write_file(d / "bench.md", to_markdown(r));
  write_file(d / "index.html", to_html(r));
  for (const auto& s : r.sections)
    for (const auto& p : s.plots) write_file(d / p.file, svg_plot(p));
}

const std::vector<Experiment>& experiments() {
  static const std::vector<Experiment> all = {
      {"raster_precision", "float edge functions vs fixed point", raster_precision},
      {"shading", "flat / Gouraud / Phong vs the analytic sphere", shading_error},
      {"texturing", "texture filters vs a supersampled truth", texture_error},
      {"oracle_modes", "double-only vs filtered vs exact coverage decisions", oracle_modes},
      {"depth_formats", "d16 / d24 / d32f z-fighting vs near/far", depth_formats},
      {"specialisation", "the specialised judge vs the general one", specialisation},
      {"reference_vs_lavapipe", "the reference pipeline vs lavapipe", reference_vs_lavapipe},
      {"judge_cost", "the judge's time vs the reference render's", judge_cost},
  };
  return all;
}

}  // namespace rasterproof::bench
