// libFuzzer target for the differential check (docs/fuzzing.md, "libFuzzer targets"): the input
// bytes choose a scene deterministically, the scene is rendered on the target and judged against
// the envelope exactly as the gate does it (gate::run_scene, gate/run_case.hpp), and a case that
// fails in a way no known failure explains (fuzz/known_failures.hpp) prints its signature, seed
// and scene JSON to stderr and aborts, so libFuzzer saves the input as a crash. Pass, Skip and a
// Fail that a known failure explains return 0. A Crash or Timeout of the target counts as a new
// failure, as it does in `rasterproof fuzz`.
//
// Input layout (read with FuzzedDataProvider, whose integers come from the end of the input):
//   last byte           the entry of the distribution table, modulo its size: entry 0 is the
//                       sound mixture ("sound", the seed picks the distribution, as in campaigns),
//                       then every distribution of fuzz/generators/scene_gen.hpp in declaration
//                       order (classic and mixture included), less those with open oracle
//                       findings (and less the mixture while any has one)
//   8 bytes before it   the seed, little-endian: the scene is fuzz::campaign_scene(seed, dist),
//                       the scene of `rasterproof fuzz --dist DIST --seed SEED`'s case 0
//   each 6 bytes before those, read backwards: one byte-directed mutation of the scene's numbers
//                       (op, two indices, a parameter: copy, midpoint, swap or nudge of floats and
//                       of whole vertex positions, rounding to a dyadic grid, special constants);
//                       at most RASTERPROOF_FUZZ_MUTATIONS (default 16). A mutation that would
//                       make the scene an invalid document (to_json_string then parse_scene
//                       rejects it) is left out, so every case is a valid scene file.
// A 9-byte input is therefore exactly a campaign case; libFuzzer's mutations of the last 9 bytes
// move between cases, and the bytes it adds in front perturb the case.
//
// Environment:
//   RASTERPROOF_FUZZ_TARGET         the target's spelling (targets::make_target; default reference)
//   RASTERPROOF_FUZZ_INJECT         NAME[,NAME]: faults of the reference target (`rasterproof faults`)
//   RASTERPROOF_FUZZ_PROFILE        target (default), spec or reference
//   RASTERPROOF_FUZZ_DIST           one distribution's name, or sound: the table is that entry alone
//   RASTERPROOF_FUZZ_MUTATIONS      the most byte-directed mutations a case applies (default 16)
//   RASTERPROOF_FUZZ_VERBOSE        1: one line per case on stderr (distribution, seed, mutations,
//                                   status)
//   RASTERPROOF_FUZZ_WRITE_CORPUS   DIR: write the seed corpus into DIR and exit (make_corpus.sh
//                                   runs this): per table entry, seeds 1-4 as 9-byte inputs and
//                                   seed 5 with 16 mutations (105 bytes)
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fuzzer/FuzzedDataProvider.h>

#include "fuzz/campaign_scene.hpp"
#include "fuzz/generators/scene_gen.hpp"
#include "gate/run_case.hpp"
#include "oracles/profile.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/viewport.hpp"
#include "reports/results.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"
#include "scene/walk.hpp"
#include "targets/target.hpp"

namespace {

namespace rp = rasterproof;
namespace scene = rasterproof::scene;

// The seed corpus, per table entry: seeds 1..kCorpusSeeds as they are (9 bytes), and seed
// kCorpusSeeds + 1 with kCorpusMutations mutations of pseudo-random bytes in front (so the corpus
// holds inputs as long as the decoder reads, and libFuzzer's length limit starts there).
constexpr std::uint64_t kCorpusSeeds = 4;
constexpr int kCorpusMutations = 16;
constexpr std::size_t kMutationBytes = 6;

struct Config {
  std::string target_spec = "reference", profile_name = "target";
  std::vector<std::string> inject;
  std::unique_ptr<rp::targets::Target> target;
  rp::oracles::PrecisionProfile profile;
  std::vector<std::string> table;  // "sound" or a distribution's name
  int max_mutations = 16;
  bool verbose = false;
};

Config& config() {
  static Config c;
  return c;
}

[[noreturn]] void die(const std::string& msg) {
  std::cerr << "differential_fuzzer: " << msg << "\n";
  std::exit(2);
}

std::string env(const char* name, std::string fallback = "") {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<std::string> default_table() {
  namespace fz = rp::fuzz;
  const auto& open = fz::distributions_with_open_findings();
  std::vector<std::string> t{std::string(fz::kSoundMixture)};
  for (fz::Distribution d : fz::all_distributions()) {
    if (std::find(open.begin(), open.end(), d) != open.end()) continue;
    if (d == fz::Distribution::mixture && !open.empty()) continue;
    t.emplace_back(fz::distribution_name(d));
  }
  return t;
}

// One input of the corpus: `mutations` groups of bytes, then the seed (little-endian) and the
// table entry, as decode reads them.
std::string encode(std::uint64_t seed, std::size_t entry, int mutations) {
  std::string bytes;
  std::uint64_t z = seed * 0x9e3779b97f4a7c15ull + entry;  // splitmix64: fixed bytes for a case
  for (std::size_t i = 0; i < std::size_t(mutations) * kMutationBytes; ++i) {
    z += 0x9e3779b97f4a7c15ull;
    std::uint64_t x = z;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    bytes.push_back(char((x ^ (x >> 31)) & 0xff));
  }
  for (int i = 0; i < 8; ++i) bytes.push_back(char((seed >> (8 * i)) & 0xff));
  bytes.push_back(char(entry));
  return bytes;
}

void write_corpus(const std::filesystem::path& dir) {
  const Config& c = config();
  std::filesystem::create_directories(dir);
  for (std::size_t e = 0; e < c.table.size(); ++e)
    for (std::uint64_t seed = 1; seed <= kCorpusSeeds + 1; ++seed) {
      const int mutations = seed > kCorpusSeeds ? kCorpusMutations : 0;
      char prefix[8];
      std::snprintf(prefix, sizeof prefix, "%02zu-", e);
      const std::filesystem::path p =
          dir / (prefix + c.table[e] + "-seed" + std::to_string(seed) + (mutations ? "-mutated" : ""));
      std::ofstream out(p, std::ios::binary);
      out << encode(seed, e, mutations);
      if (!out) die("cannot write " + p.string());
    }
}

// ---- byte-directed mutations -------------------------------------------------------------

struct Mutation {
  std::uint8_t op = 0, param = 0;
  std::uint16_t a = 0, b = 0;
};
constexpr int kMutationOps = 10;

constexpr float kConstants[] = {0.0f,    1.0f,     -1.0f,   0.5f,  -0.5f,       0.25f,      2.0f, -2.0f,
                                0x1p-8f, -0x1p-8f, 0x1p-9f, 1e-7f, 0.99999994f, 1.0000001f, 3.0f, 64.0f};

bool set_if_finite(float& x, double v) {
  const float f = float(v);
  if (!std::isfinite(f) || std::bit_cast<std::uint32_t>(f) == std::bit_cast<std::uint32_t>(x)) return false;
  x = f;
  return true;
}

// Applies `m` to `s`; false when it changes nothing (or would make a non-finite number).
bool apply(scene::Scene& s, const Mutation& m) {
  std::vector<float*> fs;
  scene::visit_floats(s, [&](float& x) { fs.push_back(&x); });
  std::vector<scene::Vec4*> ps;
  for (scene::Draw& d : s.draws)
    for (scene::Vec4& p : d.vertices.position) ps.push_back(&p);
  const int op = m.op % kMutationOps;
  if (op >= 7) {  // whole vertex positions
    if (ps.empty()) return false;
    scene::Vec4& p = *ps[m.a % ps.size()];
    const scene::Vec4& q = *ps[m.b % ps.size()];
    if (&p == &q || p == q) return false;
    if (op == 7) {
      p = q;  // a shared (or coincident) vertex
    } else if (op == 8) {
      std::swap(p, *ps[m.b % ps.size()]);  // winding, provoking vertex, strip order
    } else {
      scene::Vec4 mid;
      for (int i = 0; i < 4; ++i) {
        mid[i] = float((double(p[i]) + double(q[i])) / 2);
        if (!std::isfinite(mid[i])) return false;
      }
      p = mid;  // a vertex on the segment between two others (on an edge)
    }
    return true;
  }
  if (fs.empty()) return false;
  float& x = *fs[m.a % fs.size()];
  const float y = *fs[m.b % fs.size()];
  switch (op) {
    case 0: return set_if_finite(x, y);
    case 1: {  // round to a multiple of 2^-k
      const double scale = std::ldexp(1.0, m.param % 13);
      return set_if_finite(x, std::nearbyint(double(x) * scale) / scale);
    }
    case 2: return set_if_finite(x, kConstants[m.param % std::size(kConstants)]);
    case 3: {  // 1 to 4 ulps up or down
      const int n = 1 + (m.param >> 1) % 4;
      float v = x;
      for (int i = 0; i < n; ++i) v = std::nextafter(v, (m.param & 1) ? INFINITY : -INFINITY);
      return set_if_finite(x, v);
    }
    case 4: return set_if_finite(x, -double(x));
    case 5: return set_if_finite(x, std::ldexp(double(x), int(m.param % 13) - 6));
    case 6: return set_if_finite(x, (double(x) + double(y)) / 2);
    default: return false;
  }
}

// The scene as a scene file would give it back, or nothing when the file would be rejected.
std::optional<scene::Scene> as_document(const scene::Scene& s) {
  scene::LoadResult r = scene::parse_scene(scene::to_json_string(s));
  if (!r.ok()) return std::nullopt;
  return std::move(*r.scene);
}

struct Case {
  std::size_t entry = 0;
  std::uint64_t seed = 0;
  std::string dist;
  int mutations = 0;  // applied
  scene::Scene scene;
};

Case decode(const std::uint8_t* data, std::size_t size) {
  const Config& c = config();
  FuzzedDataProvider in(data, size);
  Case k;
  k.entry = in.ConsumeIntegral<std::uint8_t>() % c.table.size();
  k.seed = in.ConsumeIntegral<std::uint64_t>();
  k.dist = c.table[k.entry];
  k.scene = rp::fuzz::campaign_scene(k.seed, k.dist);
  if (std::vector<scene::Diagnostic> v = scene::validate(k.scene); !v.empty()) {
    std::cerr << "differential_fuzzer: the generator made an invalid scene (distribution " << k.dist << ", seed "
              << k.seed << "): " << v.front().str() << "\n"
              << scene::to_json_string(k.scene, -1);
    std::abort();
  }

  std::vector<Mutation> ms;
  while (in.remaining_bytes() >= kMutationBytes && int(ms.size()) < c.max_mutations) {
    Mutation m;
    m.op = in.ConsumeIntegral<std::uint8_t>();
    m.a = in.ConsumeIntegral<std::uint16_t>();
    m.b = in.ConsumeIntegral<std::uint16_t>();
    m.param = in.ConsumeIntegral<std::uint8_t>();
    ms.push_back(m);
  }
  if (ms.empty()) return k;

  // All mutations at once when the result is a valid document; else one at a time, each kept
  // only when the scene stays valid.
  scene::Scene all = k.scene;
  int changed = 0;
  for (const Mutation& m : ms) changed += apply(all, m);
  if (changed == 0) return k;
  if (std::optional<scene::Scene> doc = as_document(all)) {
    k.scene = std::move(*doc);
    k.mutations = changed;
    return k;
  }
  for (const Mutation& m : ms) {
    scene::Scene next = k.scene;
    if (!apply(next, m)) continue;
    if (std::optional<scene::Scene> doc = as_document(next)) {
      k.scene = std::move(*doc);
      ++k.mutations;
    }
  }
  return k;
}

// ---- the verdict ---------------------------------------------------------------------------

[[noreturn]] void report(const Case& k, const rp::reports::CaseResult& r) {
  const Config& c = config();
  std::string inject;
  for (const std::string& f : c.inject) inject += " --inject " + f;
  std::ostream& e = std::cerr;
  e << "differential_fuzzer: a " << rp::reports::to_string(r.status) << " no known failure explains, target "
    << c.target_spec << (inject.empty() ? "" : " (" + inject.substr(1) + ")") << ", profile " << c.profile_name << "\n";
  e << "signature: " << rp::reports::signature(r) << "\n";
  e << "case: distribution " << k.dist << " (table entry " << k.entry << "), seed " << k.seed << ", " << k.mutations
    << " byte-directed mutation(s) applied\n";
  if (!r.message.empty()) e << "message: " << r.message << "\n";
  if (r.status == rp::reports::Status::fail)
    e << "pixels: " << r.exact << " exact, " << r.permitted << " permitted, " << r.violation << " violation(s)\n";
  for (const rp::reports::ViolationNote& v : r.violations)
    e << "  (" << v.x << ", " << v.y << ") draw " << v.draw << " primitive " << v.primitive << ": " << v.reason
      << (v.bound.empty() ? "" : " [" + v.bound + "]") << "\n";
  e << "reproduce: save the scene below as scene.json, then\n"
    << "  rasterproof check scene.json --target " << c.target_spec << inject << " --profile " << c.profile_name << "\n";
  if (k.mutations == 0)
    e << "  or: rasterproof fuzz --target " << c.target_spec << inject << " --profile " << c.profile_name << " --dist "
      << k.dist << " --seed " << k.seed << " --cases 1 --out DIR\n";
  e << "scene:\n" << scene::to_json_string(k.scene, -1);
  e.flush();
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  Config& c = config();
  c.target_spec = env("RASTERPROOF_FUZZ_TARGET", "reference");
  c.profile_name = env("RASTERPROOF_FUZZ_PROFILE", "target");
  c.inject = split(env("RASTERPROOF_FUZZ_INJECT"), ',');
  if (const std::string d = env("RASTERPROOF_FUZZ_DIST"); !d.empty()) {
    if (!rp::fuzz::campaign_distribution(0, d)) die("unknown distribution '" + d + "' in RASTERPROOF_FUZZ_DIST");
    c.table = {d};
  } else {
    c.table = default_table();
  }
  if (const std::string m = env("RASTERPROOF_FUZZ_MUTATIONS"); !m.empty()) {
    char* end = nullptr;
    const long v = std::strtol(m.c_str(), &end, 10);
    if (*end || v < 0 || v > 1000) die("RASTERPROOF_FUZZ_MUTATIONS must be a number in [0, 1000]");
    c.max_mutations = int(v);
  }
  c.verbose = env("RASTERPROOF_FUZZ_VERBOSE") == "1";
  if (const std::string dir = env("RASTERPROOF_FUZZ_WRITE_CORPUS"); !dir.empty()) {
    write_corpus(dir);
    std::exit(0);
  }

  rp::targets::TargetOptions opt;
  for (const std::string& name : c.inject) {
    const auto f = rp::pipeline::fault_from_name(name);
    if (!f) die("unknown fault '" + name + "' in RASTERPROOF_FUZZ_INJECT (`rasterproof faults` lists them)");
    opt.inject.add(*f);
  }
  std::string error;
  c.target = rp::targets::make_target(c.target_spec, opt, error);
  if (!c.target) die("target '" + c.target_spec + "': " + error);
  if (c.profile_name == "target") {
    c.profile = c.target->profile();
  } else if (!rp::oracles::profile_by_name(c.profile_name, rp::pipeline::kDefaultSubpixelBits, c.profile)) {
    die("unknown profile '" + c.profile_name + "' in RASTERPROOF_FUZZ_PROFILE (target, spec or reference)");
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Config& c = config();
  Case k;
  rp::reports::CaseResult r;
  try {
    k = decode(data, size);
    r = rp::gate::run_scene(*c.target, c.profile, "libfuzzer", k.scene);
  } catch (const std::exception& e) {
    std::cerr << "differential_fuzzer: exception: " << e.what() << " (distribution " << k.dist << ", seed " << k.seed
              << ")\nscene:\n"
              << scene::to_json_string(k.scene, -1);
    std::abort();
  }
  using rp::reports::Status;
  if (c.verbose)
    std::cerr << "case: distribution " << k.dist << ", seed " << k.seed << ", " << k.mutations
              << " mutation(s): " << rp::reports::to_string(r.status)
              << (r.explained_by.empty() ? "" : " (known: " + r.explained_by + ")") << "\n";
  if (r.status == Status::pass || r.status == Status::skip) return 0;
  if (r.status == Status::fail && !r.explained_by.empty()) return 0;
  report(k, r);  // an unexplained Fail; a Crash or Timeout is a new failure too, as in campaigns
}
