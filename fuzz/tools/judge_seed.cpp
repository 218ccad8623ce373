// judge_seed SEED... [--dist NAME] [--campaign] [--profile spec|reference] [--subpixel-bits N]
// [--inject FAULT] [--json]:
// samples fuzz::sample_scene(SEED) (or the named distribution's scene of SEED, fuzz::Distribution;
// with --campaign the scene `rasterproof fuzz` renders for the case of seed SEED, under --dist or
// the sound mixture: fuzz::campaign_scene), renders
// it on the clean reference pipeline (with --inject: with that fault, judged against the clean
// render) and judges it; prints the violations (and the scene JSON with --json), and with
// --quiet a count of the seeds violated per profile (a fault's kill rate). A campaign / debugging
// aid: a failing seed of the property suites reproduces here.
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "fuzz/campaign_scene.hpp"
#include "fuzz/generators/scene_gen.hpp"
#include "oracles/judge.hpp"
#include "pipeline/faults.hpp"
#include "pipeline/render.hpp"
#include "scene/json.hpp"
#include "scene/validate.hpp"

int main(int argc, char** argv) {
  using namespace rasterproof;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> files;
  std::vector<std::string> profiles{"reference", "spec"};
  bool json = false, quiet = false, campaign = false;
  int subpixel_bits = 8;
  std::optional<fuzz::Distribution> dist;
  std::string dist_name;
  int px = -1, py = -1;
  pipeline::RenderOptions faulty;
  bool inject = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json")
      json = true;
    else if (a == "--profile" && i + 1 < argc)
      profiles = {argv[++i]};
    else if (a == "--dist" && i + 1 < argc) {
      dist_name = argv[++i];
      dist = fuzz::distribution_by_name(dist_name);
      if (!dist && dist_name != "sound") {
        std::cerr << "unknown distribution " << argv[i] << "\n";
        return 2;
      }
    } else if (a == "--pixel" && i + 2 < argc)
      px = std::atoi(argv[++i]), py = std::atoi(argv[++i]);
    else if (a == "--range" && i + 2 < argc) {
      const std::uint64_t a0 = std::strtoull(argv[i + 1], nullptr, 10), a1 = std::strtoull(argv[i + 2], nullptr, 10);
      for (std::uint64_t k = a0; k <= a1; ++k) seeds.push_back(k);
      i += 2;
    } else if (a == "--inject" && i + 1 < argc) {
      const auto f = pipeline::fault_from_name(argv[++i]);
      if (!f) {
        std::cerr << "unknown fault " << argv[i] << "\n";
        return 2;
      }
      faulty.faults.add(*f);
      inject = true;
    } else if (a == "--quiet")
      quiet = true;
    else if (a == "--campaign")
      campaign = true;
    else if (a == "--subpixel-bits" && i + 1 < argc)
      subpixel_bits = std::atoi(argv[++i]);
    else if (a == "--scene" && i + 1 < argc)
      files.push_back(argv[++i]), seeds.push_back(0);
    else
      seeds.push_back(std::strtoull(argv[i], nullptr, 10));
  }
  int bad = 0;
  std::vector<int> violated(profiles.size(), 0);
  int judged = 0;
  for (std::uint64_t seed : seeds) {
    scene::Scene s;
    if (seed == 0 && !files.empty()) {
      auto r = scene::load_scene_file(files.front());
      files.erase(files.begin());
      if (!r.ok()) return 2;
      s = *r.scene;
    } else {
      s = campaign ? fuzz::campaign_scene(seed, dist_name)
          : dist   ? fuzz::sample_scene(seed, *dist)
                   : fuzz::sample_scene(seed);
    }
    if (!scene::validate(s).empty()) {
      std::cout << "seed " << seed << ": invalid scene\n";
      continue;
    }
    if (json) std::cout << scene::to_json_string(s) << "\n";
    const image::Framebuffer clean = pipeline::render(s);
    const image::Framebuffer fb = inject ? pipeline::render(s, faulty) : clean;
    ++judged;
    for (std::size_t pi = 0; pi < profiles.size(); ++pi) {
      const std::string& pn = profiles[pi];
      oracles::PrecisionProfile p;
      if (!oracles::profile_by_name(pn, subpixel_bits, p)) return 2;
      const oracles::Verdict v = oracles::judge(s, fb, &clean, p);
      violated[pi] += v.violation != 0;
      if (!quiet || v.violation) std::cout << "seed " << seed << " " << pn << ": " << v.violation << " violations\n";
      for (std::size_t k = 0; k < v.violations.size() && k < 8; ++k) {
        const auto& x = v.violations[k];
        std::cout << "  (" << x.x << "," << x.y << ") " << oracles::reason_name(x.reason) << " draw " << x.draw
                  << " prim " << x.primitive << ": " << x.bound << "\n";
      }
      bad += v.violation != 0;
      if (px >= 0) {
        const auto tv = fb.color(std::uint32_t(px), std::uint32_t(py));
        std::cout << "  target " << tv[0] << " " << tv[1] << " " << tv[2] << " " << tv[3] << "\n";
        oracles::SceneOracle o(s, p);
        for (std::size_t i = 0; i < o.prims().size(); ++i) {
          const oracles::Prim& t = o.prims()[i];
          oracles::CoverageStats cs;
          const auto sv = oracles::classify(t, px, py, p, cs);
          std::cout << "  prim#" << i << " draw " << t.draw << " prim " << t.prim << " piece " << t.piece << " cover "
                    << int(sv.cover) << " und " << int(sv.undecided_edges) << " bbox [" << t.bbox.x0 << "," << t.bbox.y0
                    << "," << t.bbox.x1 << "," << t.bbox.y1 << ")\n";
          if (sv.cover != oracles::Cover::must_not) {
            const auto c = o.fragment_color(int(i), px, py);
            std::cout << "     colour";
            for (const auto& ci : c) std::cout << " [" << ci.lo << "," << ci.hi << "]";
            const auto z = o.fragment_depth(int(i), px, py);
            std::cout << " depth [" << z.lo << "," << z.hi << "] bias [" << t.depth_bias.lo << "," << t.depth_bias.hi
                      << "] z0 [" << t.v[0].z.lo << "," << t.v[0].z.hi << "] z1 [" << t.v[1].z.lo << "," << t.v[1].z.hi
                      << "] z2 [" << t.v[2].z.lo << "," << t.v[2].z.hi << "]\n";
          }
          for (const auto& sv2 : t.v)
            std::cout << "     col [" << sv2.color[0].lo << "," << sv2.color[0].hi << "] x [" << sv2.xlo / 256.0 << ","
                      << sv2.xhi / 256.0 << "] y [" << sv2.ylo / 256.0 << "," << sv2.yhi / 256.0 << "]\n";
        }
        const auto e = o.evaluate(px, py);
        std::cout << "  env r [" << e.color[0].lo << "," << e.color[0].hi << "] states " << e.states.size() << "\n";
      }
    }
  }
  if (quiet)
    for (std::size_t pi = 0; pi < profiles.size(); ++pi)
      std::cout << profiles[pi] << ": " << violated[pi] << " of " << judged << " scenes violated\n";
  return bad ? 1 : 0;
}
