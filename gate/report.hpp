// HTML reports of runs (docs/reports.md): which cases get a page, the folders behind them, and
// `rasterproof report RESULTS -o DIR`.
//
// A gate's or a check's report gives every case a page; a campaign's gives one to the first case
// of each signature (new or explained by a known failure) and to each reduced scene, and lists
// every case. A case folder (reports/case_artifacts.hpp) already in DIR/cases/ is kept (gate
// --report has its workers write them as they judge); one next to the saved results is copied;
// the others are rendered again on the run's target in worker processes (gate/pool.hpp), a crash
// or hang costing one case its images, as `render` says: the cases that did not pass (default),
// every case, or none (pages without images).
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "reports/results.hpp"

namespace rasterproof::gate {

enum class ReportRender { failing, all, none };

struct ReportOptions {
  std::filesystem::path out;
  ReportRender render = ReportRender::failing;
  int jobs = 1;
  double timeout_s = 300;        // per case rendered
  std::string program;           // this program: workers run `program gate-worker ...`
  std::vector<std::string> env;  // NAME=VALUE for the target (a run's own are added)
};

// The report of a gate or check run; returns 0, or 3 with a message when it cannot be written.
int write_report(const reports::RunResults& r, const ReportOptions& o, std::ostream& msg,
                 const std::filesystem::path& saved_from = {});

// The report of a campaign folder (fuzz/campaign.hpp: results.json, cases.jsonl, failures/).
int write_campaign_report(const std::filesystem::path& campaign, const ReportOptions& o, std::ostream& msg);

// `rasterproof report RESULTS -o DIR`: RESULTS is a gate's JSON (--json, or a report's
// results.json), a campaign folder or its results.json. 0, 2 (unreadable input) or 3.
int report_from_saved(const std::filesystem::path& results, const ReportOptions& o, std::ostream& msg);

}  // namespace rasterproof::gate
