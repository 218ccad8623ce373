#include "gate/report.hpp"

#include <fstream>
#include <map>
#include <optional>

#include "gate/pool.hpp"
#include "gate/worker.hpp"
#include "reports/html.hpp"

namespace rasterproof::gate {

namespace fs = std::filesystem;
using reports::CasePage;
using reports::CaseResult;
using reports::Status;

namespace {

// A case whose folder is rendered again: a scene file or a campaign's generated case.
struct RenderJob {
  std::size_t page = 0;  // the page it is for
  std::string name, path;
  nlohmann::json generate;  // {"seed", "dist"} or null
  fs::path dir;
  std::optional<CaseResult> result;
};

// Renders the jobs' folders on the run's target in worker processes; a job whose worker
// crashes or hangs keeps no folder (its page then has no images).
void render_folders(std::vector<RenderJob>& jobs, const WorkerConfig& wc, const std::vector<std::string>& env,
                    const ReportOptions& o, std::ostream& msg) {
  if (jobs.empty()) return;
  std::vector<std::string> argv = {o.program, "gate-worker"};
  for (std::string& a : worker_arguments(wc)) argv.push_back(std::move(a));
  WorkerPool pool(argv, std::max(1, std::min<int>(o.jobs, int(jobs.size()))), o.timeout_s, 120, env);
  std::string error;
  if (!pool.start(error)) {
    msg << "rasterproof report: cannot render the images of " << jobs.size() << " case(s) on " << wc.target << ": "
        << error << " (their pages have none)\n";
    return;
  }
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    Job j{i, jobs[i].name, jobs[i].path, {{"artifacts", jobs[i].dir.string()}}, 0};
    if (!jobs[i].generate.is_null()) j.request["generate"] = jobs[i].generate;
    pool.submit(std::move(j));
  }
  msg << "rasterproof report: rendering the images of " << jobs.size() << " case(s) on "
      << pool.hello().value("target", wc.target) << "\n";
  while (auto f = pool.next()) jobs[f->id].result = std::move(f->result);
  if (!pool.interrupted()) pool.finish();
  pool.stop();
}

bool has_folder(const fs::path& dir) { return fs::exists(dir / "case.json"); }

// A case folder next to saved results, copied into the report (when they are not one folder).
void copy_saved_folder(const fs::path& saved_from, const std::string& slug, const fs::path& dir) {
  if (saved_from.empty()) return;
  const fs::path from = saved_from / "cases" / slug;
  std::error_code ec;
  if (!has_folder(from) || fs::equivalent(from, dir, ec)) return;
  fs::create_directories(dir);
  fs::copy(from, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
}

bool wants_images(const CaseResult& c, ReportRender r) {
  if (r == ReportRender::none || c.bad_input) return false;
  if (c.status == Status::skip || c.status == Status::crash || c.status == Status::timeout) return false;
  return r == ReportRender::all || c.status != Status::pass;
}

std::vector<std::string> run_env(const std::vector<std::string>& saved, const std::vector<std::string>& extra) {
  std::vector<std::string> env = saved;
  env.insert(env.end(), extra.begin(), extra.end());
  return env;
}

bool write_json(const fs::path& p, const nlohmann::json& j, std::ostream& msg) {
  std::ofstream out(p);
  out << j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  if (!out) msg << "rasterproof report: cannot write " << p.string() << "\n";
  return bool(out);
}

}  // namespace

int write_report(const reports::RunResults& r, const ReportOptions& o, std::ostream& msg, const fs::path& saved_from) {
  try {
    fs::create_directories(o.out / "cases");
    std::vector<CasePage> pages;
    std::vector<RenderJob> jobs;
    for (const CaseResult& c : r.cases) {
      CasePage pg{c, reports::case_slug(c.name), c.path.empty() ? "" : reports::check_command(r, c.path), {}, {}};
      const fs::path dir = o.out / "cases" / pg.slug;
      copy_saved_folder(saved_from, pg.slug, dir);
      if (!has_folder(dir) && wants_images(c, o.render))
        jobs.push_back({pages.size(), c.name, c.path, nullptr, dir, std::nullopt});
      pages.push_back(std::move(pg));
    }
    render_folders(jobs, {r.target, r.inject, r.profile.empty() ? "target" : r.profile, o.timeout_s},
                   run_env(r.env, o.env), o, msg);
    for (const RenderJob& j : jobs)
      if (j.result)
        pages[j.page].facts.emplace_back("images", "rendered again by `rasterproof report` (" +
                                                       std::string(reports::to_string(j.result->status)) +
                                                       " this time)");
    reports::write_run_report(r, o.out, pages);
    if (!write_json(o.out / "results.json", reports::to_json(r), msg)) return 3;
  } catch (const std::exception& e) {
    msg << "rasterproof report: cannot write the report in " << o.out.string() << ": " << e.what() << "\n";
    return 3;
  }
  msg << "report: " << (o.out / "index.html").string() << "\n";
  return 0;
}

namespace {

std::vector<nlohmann::json> read_case_lines(const fs::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.is_object()) out.push_back(std::move(j));
  }
  return out;
}

// What a campaign's case line says, as a result (for a page whose case is not rendered again).
CaseResult result_of_line(const nlohmann::json& line, const std::string& name) {
  CaseResult c;
  c.name = name;
  c.status = reports::status_from_string(line.value("status", "Fail")).value_or(Status::fail);
  c.message = line.value("message", "");
  c.explained_by = line.value("explained_by", "");
  c.violation = line.value("violation", std::uint64_t{0});
  c.seconds = line.value("seconds", 0.0);
  c.render_seconds = line.value("render_seconds", 0.0);
  c.judge_seconds = line.value("judge_seconds", 0.0);
  if (line.contains("first_violation")) {
    const nlohmann::json& v = line["first_violation"];
    c.violations.push_back({v.value("x", 0), v.value("y", 0), v.value("draw", -1), v.value("primitive", -1),
                            v.value("reason", ""), v.value("bound", "")});
  }
  return c;
}

struct CampaignPage {
  CasePage page;
  const nlohmann::json* line = nullptr;
  std::string scene_path;  // a reduced scene's file; empty: the generated case
};

}  // namespace

int write_campaign_report(const fs::path& campaign, const ReportOptions& o, std::ostream& msg) {
  std::ifstream in(campaign / "results.json");
  const nlohmann::json res = nlohmann::json::parse(in, nullptr, false);
  if (res.is_discarded() || !res.contains("rasterproof_campaign")) {
    msg << "rasterproof report: " << (campaign / "results.json").string() << " is not a campaign's results\n";
    return 2;
  }
  const std::vector<nlohmann::json> lines = read_case_lines(campaign / "cases.jsonl");
  std::map<std::uint64_t, const nlohmann::json*> by_case;
  std::map<std::string, const nlohmann::json*> first_known;
  for (const nlohmann::json& l : lines) {
    const std::uint64_t k = l.value("case", std::uint64_t{0});
    by_case[k] = &l;
    if (l.contains("explained_by")) {
      const nlohmann::json*& f = first_known[l["explained_by"].get<std::string>()];
      if (!f || k < f->value("case", std::uint64_t{0})) f = &l;
    }
  }
  reports::RunResults run;  // the campaign's target, for the command lines
  run.target = res.value("target", "reference");
  run.inject = res.value("inject", std::vector<std::string>{});
  run.profile = res.value("profile", "target");
  run.env = res.value("env", std::vector<std::string>{});
  std::vector<CampaignPage> pages;
  const auto add_case = [&](const nlohmann::json& line, std::vector<std::pair<std::string, std::string>> facts) {
    const std::uint64_t k = line.value("case", std::uint64_t{0});
    CampaignPage p;
    p.line = &line;
    p.page.slug = reports::case_slug("case-" + std::to_string(k));
    p.page.result =
        result_of_line(line, "case " + std::to_string(k) + " (seed " + std::to_string(line.value("seed", 0)) + ", " +
                                 line.value("dist", "") + ")");
    facts.emplace_back("case", std::to_string(k));
    facts.emplace_back("seed", std::to_string(line.value("seed", 0)));
    facts.emplace_back("distribution", line.value("dist", ""));
    p.page.facts = std::move(facts);
    p.page.reproduce = reports::check_command(run, (o.out / "cases" / p.page.slug / "scene.json").string()) +
                       "\n# or regenerate the whole campaign: " + res.value("command", "");
    pages.push_back(std::move(p));
    return pages.size() - 1;
  };
  for (const nlohmann::json& f : res.value("failures", nlohmann::json::array())) {
    const auto it = by_case.find(f.value("first_case", std::uint64_t{0}));
    if (it == by_case.end()) continue;
    const std::size_t orig = add_case(
        *it->second,
        {{"signature", f.value("signature", "")}, {"cases with this signature", std::to_string(f.value("count", 0))}});
    const fs::path minimal = campaign / f.value("dir", "") / "minimal.json";
    if (!fs::exists(minimal)) continue;
    CampaignPage m;
    const std::string name = "case " + std::to_string(f.value("first_case", 0)) + " reduced";
    m.page.slug = reports::case_slug("case-" + std::to_string(f.value("first_case", 0)) + "-minimal");
    m.page.result.name = name;
    m.page.result.path = minimal.string();
    m.scene_path = minimal.string();
    const nlohmann::json red = f.value("reduction", nlohmann::json::object());
    m.page.facts = {{"signature", f.value("signature", "")},
                    {"reduction", red.value("size_before", "") + " -> " + red.value("size_after", "") + " in " +
                                      std::to_string(red.value("tests", 0)) + " tests, " +
                                      std::to_string(red.value("seconds", 0.0)) + " s"}};
    m.page.reproduce = reports::check_command(run, minimal.string());
    m.page.links.emplace_back("the case it was reduced from", "../" + pages[orig].page.slug + "/index.html");
    pages[orig].page.links.emplace_back("the reduced scene", "../" + m.page.slug + "/index.html");
    pages.push_back(std::move(m));
  }
  for (const auto& [id, line] : first_known) add_case(*line, {{"known failure", id}});
  std::vector<RenderJob> jobs;
  for (std::size_t i = 0; i < pages.size(); ++i) {
    CampaignPage& p = pages[i];
    const fs::path dir = o.out / "cases" / p.page.slug;
    if (has_folder(dir) || o.render == ReportRender::none) continue;
    const bool generated = p.scene_path.empty();
    if (generated && !wants_images(p.page.result, ReportRender::failing)) continue;
    jobs.push_back({i, p.page.result.name, p.scene_path,
                    generated ? nlohmann::json{{"seed", p.line->value("seed", 0)}, {"dist", p.line->value("dist", "")}}
                              : nlohmann::json(),
                    dir, std::nullopt});
  }
  render_folders(jobs, {run.target, run.inject, run.profile, o.timeout_s}, run_env(run.env, o.env), o, msg);
  for (RenderJob& j : jobs) {
    if (!j.result) continue;
    CaseResult& c = pages[j.page].page.result;
    const std::string name = c.name, path = c.path;
    c = std::move(*j.result);
    c.name = name, c.path = path;
  }
  try {
    std::vector<CasePage> out;
    for (CampaignPage& p : pages) out.push_back(std::move(p.page));
    reports::write_campaign_report(res, lines, o.out, out);
  } catch (const std::exception& e) {
    msg << "rasterproof report: cannot write the report in " << o.out.string() << ": " << e.what() << "\n";
    return 3;
  }
  msg << "report: " << (o.out / "index.html").string() << "\n";
  return 0;
}

int report_from_saved(const fs::path& results, const ReportOptions& o, std::ostream& msg) {
  fs::path file = results;
  if (fs::is_directory(results)) file = results / "results.json";
  std::ifstream in(file);
  if (!in) {
    msg << "rasterproof report: cannot read " << file.string() << "\n";
    return 2;
  }
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) {
    msg << "rasterproof report: " << file.string() << " is not JSON\n";
    return 2;
  }
  if (j.contains("rasterproof_campaign"))
    return write_campaign_report(file.parent_path().empty() ? "." : file.parent_path(), o, msg);
  if (!j.contains("rasterproof_results")) {
    msg << "rasterproof report: " << file.string() << " is neither a gate's results (--json) nor a campaign's\n";
    return 2;
  }
  reports::RunResults r;
  try {
    r = reports::run_from_json(j);
  } catch (const std::exception& e) {
    msg << "rasterproof report: " << file.string() << ": " << e.what() << "\n";
    return 2;
  }
  return write_report(r, o, msg, file.parent_path());
}

}  // namespace rasterproof::gate
