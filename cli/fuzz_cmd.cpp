// `rasterproof fuzz --target T [--inject F]... [--profile P] [--dist NAME] [--seed N]
// (--cases N | --duration S) [--jobs N] [--shard I/N] [--env NAME=VALUE]... [--timeout S]
// [--stop-after N] [--batch N] [--reduce-seconds S | --no-reduce] [--resume] --out DIR [--report DIR]`:
// a fuzzing campaign (fuzz/campaign.hpp, docs/fuzzing.md), and its HTML report (docs/reports.md).
// Exit codes: 0 no unexplained failure; 1 new failures (OUT/failures/); 2 bad usage or input;
// 3 harness error; 130 interrupted (what was judged is kept; --resume continues).
// `rasterproof merge DIR... --out DIR`: the shards of a campaign as one (exit 0, or 2 when the
// folders are not of one campaign).
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "cli/commands.hpp"
#include "fuzz/campaign.hpp"
#include "gate/pool.hpp"
#include "gate/report.hpp"
#include "reports/summary.hpp"

namespace rasterproof::cli {

namespace {

// The campaign's envelope tightness (results.json "envelope"), in all and per family.
void print_tightness(const std::filesystem::path& results) {
  std::ifstream in(results);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("envelope")) return;
  const auto line = [](const nlohmann::json& c) {
    return reports::tightness_line(c.value("covered_pixels", std::uint64_t{0}),
                                   c.value("tight_pixels", std::uint64_t{0}));
  };
  const nlohmann::json& e = j["envelope"];
  std::cout << "  envelope: " << line(e) << "\n";
  const nlohmann::json families = e.value("by_family", nlohmann::json::object());
  for (const auto& [family, c] : families.items()) std::cout << "    " << family << ": " << line(c) << "\n";
}

}  // namespace

void register_fuzz(CLI::App& app, int& exit_code) {
  struct Opts {
    fuzz::CampaignOptions c;
    std::uint64_t cases = 0;
    double duration = 0;
    std::size_t stop_after = 0;
    std::string shard = "1/1", report;
  };
  auto o = std::make_shared<Opts>();
  o->c.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* sub = app.add_subcommand("fuzz", "Run a fuzzing campaign: generated scenes judged on a target");
  sub->add_option("--target", o->c.target, "Target: reference, vulkan[:NAME], gl[:DRIVER], exec:COMMAND")
      ->capture_default_str();
  sub->add_option("--inject", o->c.inject, "Fault of the reference target (repeatable)")->allow_extra_args(false);
  sub->add_option("--profile", o->c.profile,
                  "Precision profile: target, reference, or spec[+binary32][+triangulated] (docs/tolerances.md)")
      ->capture_default_str();
  sub->add_option("--dist", o->c.dist, "Distribution: sound (the sound mixture) or a generator's name")
      ->capture_default_str();
  sub->add_option("--seed", o->c.seed, "Seed of case 0 (case k has seed SEED + k)")->capture_default_str();
  auto* n = sub->add_option("--cases", o->cases, "Cases to run (of this shard, resumed ones included)");
  auto* d = sub->add_option("--duration", o->duration, "Seconds to run");
  n->excludes(d);
  sub->add_option("--jobs", o->c.jobs, "Worker processes (default: the number of cores)");
  sub->add_option("--shard", o->shard, "Shard I of N (1-based): case k when k mod N = I - 1")->capture_default_str();
  sub->add_option("--env", o->c.env, "NAME=VALUE for the target's environment (repeatable)")->allow_extra_args(false);
  sub->add_option("--timeout", o->c.timeout_s, "Seconds a case may take before it is a Timeout")
      ->check(seconds_limit())
      ->capture_default_str();
  auto* stop = sub->add_option("--stop-after", o->stop_after, "Stop once this many new signatures are found");
  sub->add_option("--batch", o->c.batch, "Cases a worker renders in one submission")->capture_default_str();
  sub->add_option("--reduce-seconds", o->c.reduce_seconds, "Seconds the reduction of a new failure may take")
      ->capture_default_str();
  sub->add_flag("!--no-reduce", o->c.reduce, "Save new failures unreduced");
  sub->add_flag("--resume", o->c.resume, "Continue the campaign in --out (its cases.jsonl)");
  sub->add_option("--out", o->c.out, "Output folder")->required();
  sub->add_option("--report", o->report, "Write the campaign's HTML report into this folder (docs/reports.md)");
  sub->callback([o, n, d, stop, &exit_code] {
    fuzz::CampaignOptions c = o->c;
    if (n->count() == 0 && d->count() == 0) {
      std::cerr << "rasterproof fuzz: give --cases N or --duration S\n";
      exit_code = 2;
      return;
    }
    if (n->count()) c.cases = o->cases;
    if (d->count()) c.duration_s = o->duration;
    if (stop->count()) c.stop_after = o->stop_after;
    const auto slash = o->shard.find('/');
    try {
      c.shard_index = std::stoi(o->shard.substr(0, slash));
      c.shard_count = std::stoi(o->shard.substr(slash + 1));
    } catch (const std::exception&) {
      c.shard_count = 0;
    }
    if (slash == std::string::npos || c.shard_count < 1 || c.shard_index < 1 || c.shard_index > c.shard_count ||
        c.jobs < 1 || c.timeout_s <= 0 || c.batch < 1 || c.reduce_seconds < 0) {
      std::cerr << "rasterproof fuzz: --shard I/N with 1 <= I <= N, --jobs >= 1, --batch >= 1, --timeout > 0, "
                   "--reduce-seconds >= 0\n";
      exit_code = 2;
      return;
    }
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    c.program = ec ? std::string("rasterproof") : self.string();
    c.progress = ::isatty(2) != 0;
    c.command = "rasterproof fuzz --target " + c.target + " --dist " + c.dist + " --seed " + std::to_string(c.seed) +
                (c.cases ? " --cases " + std::to_string(*c.cases) : " --duration " + std::to_string(*c.duration_s)) +
                " --shard " + o->shard + " --out " + c.out.string();
    for (const auto& f : c.inject) c.command += " --inject " + f;
    for (const auto& e : c.env) c.command += " --env " + e;
    gate::install_stop_handlers();
    exit_code = fuzz::run_campaign(c, std::cerr, std::cout);
    if (exit_code != 2) print_tightness(c.out / "results.json");
    if (!o->report.empty() && exit_code != 2 && std::filesystem::exists(c.out / "results.json")) {
      gate::ReportOptions ro;
      ro.out = o->report;
      ro.program = c.program;
      ro.jobs = c.jobs;
      ro.timeout_s = std::max(c.timeout_s, 60.0);
      const int r = gate::write_campaign_report(c.out, ro, std::cerr);
      if (r && !exit_code) exit_code = r;
    }
  });
}

void register_merge(CLI::App& app, int& exit_code) {
  struct Opts {
    std::vector<std::filesystem::path> in;
    std::filesystem::path out;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = app.add_subcommand("merge", "Combine the folders of a campaign's shards into one");
  sub->add_option("dirs", o->in, "Campaign folders (rasterproof fuzz --out)")->required();
  sub->add_option("--out", o->out, "Output folder")->required();
  sub->callback([o, &exit_code] { exit_code = fuzz::merge_campaigns(o->in, o->out, std::cout); });
}

}  // namespace rasterproof::cli
