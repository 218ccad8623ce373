// The HTML report (docs/reports.md): a folder a reviewer opens from disk, offline, with nothing
// fetched from a network. It is written from the results model (reports/results.hpp) and, for
// each case that has one, the case's folder of images and per-pixel verdicts
// (reports/case_artifacts.hpp), which must already be in DIR/cases/SLUG/:
//   index.html       counts per status, regressions first, the envelope's tightness per family
//                    (a table with bars), a per-feature table, the slowest
//                    cases, for a campaign its throughput, known failures, new signatures with
//                    their reductions, coverage and (with faults injected) fault sensitivity
//   cases-N.html     every case, kCasesPerListPage a page, each linked to its page when it has one
//   cases/SLUG/index.html  the case page: images, verdict map, flicker, swipe, zoom with a pixel
//                    grid, the pixel inspector (report.js), statistics, the scene (collapsed) and
//                    the command line that reproduces the case
//   report.css, report.js  the page's style and behaviour, the same for every report
// Every string from a scene, a result or a target's output goes through html_escape (text and
// attributes) or script_json (data in a script element); none becomes markup.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/results.hpp"

namespace rasterproof::reports {

inline constexpr std::size_t kCasesPerListPage = 1000;

std::string html_escape(std::string_view s);
// JSON for a <script> element: "<", ">" and "&" written as \u escapes, so no "</script>" or
// "<!--" in any string ends or changes the element.
std::string script_json(const nlohmann::json& j);
// The folder name of a case: its name's letters, digits, '-' and '_' (others become '-'), cut
// to 60 characters, then 8 hex digits of its FNV-1a hash (two names never share a folder).
std::string case_slug(std::string_view name);

// A case page's content beyond its result.
struct CasePage {
  CaseResult result;
  std::string slug;
  std::string reproduce;                                   // the command that reproduces the case
  std::vector<std::pair<std::string, std::string>> facts;  // more rows for its summary table
  std::vector<std::pair<std::string, std::string>> links;  // label -> href relative to the page
};

// A gate's or a check's report: the index and list pages of every case of `r`, and a page for
// each of `pages` (with images where its folder, DIR/cases/SLUG, has them).
void write_run_report(const RunResults& r, const std::filesystem::path& dir, const std::vector<CasePage>& pages);

// A campaign's report from its results.json, its case lines (cases.jsonl) and the pages of the
// cases it shows (the first case of each signature, known or new, and the reduced scenes).
void write_campaign_report(const nlohmann::json& results, const std::vector<nlohmann::json>& cases,
                           const std::filesystem::path& dir, const std::vector<CasePage>& pages);

// The command line that reproduces a case of a run on its target (check of its scene file).
std::string check_command(const RunResults& r, const std::string& scene_path);

}  // namespace rasterproof::reports
