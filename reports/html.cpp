#include "reports/html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "reports/junit.hpp"
#include "reports/summary.hpp"
#include "scene/fnv.hpp"

namespace rasterproof::reports {

namespace fs = std::filesystem;

extern const char kReportCss[];
extern const char kReportJs[];

std::string html_escape(std::string_view s) { return xml_escape(s); }

std::string script_json(const nlohmann::json& j) {
  const std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string o;
  o.reserve(s.size());
  for (const char ch : s) {
    if (ch == '<')
      o += "\\u003c";
    else if (ch == '>')
      o += "\\u003e";
    else if (ch == '&')
      o += "\\u0026";
    else
      o += ch;
  }
  return o;
}

std::string case_slug(std::string_view name) {
  std::string s;
  for (const char ch : name.substr(0, 60)) {
    const bool ok =
        (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' || ch == '_';
    s += ok ? ch : '-';
  }
  Fnv1a h;
  h.bytes(name.data(), name.size());
  return s + "-" + hex_digest(h.h).substr(8);
}

namespace {

std::string esc(std::string_view s) { return html_escape(s); }

std::string num(double v, int digits = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::string joined(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

void write_file(const fs::path& p, const std::string& content) {
  fs::create_directories(p.parent_path());
  std::ofstream o(p, std::ios::binary);
  o << content;
  if (!o) throw std::runtime_error("cannot write " + p.string());
}

// A page: its head links the shared style and script, `root` the path back to the report.
std::string page_head(const std::string& title, const std::string& root) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'self'; img-src 'self' data:; "
         "style-src 'self'; connect-src 'none'\">"
         "<title>" +
         esc(title) + "</title><link rel=\"stylesheet\" href=\"" + root +
         "report.css\">"
         "<script src=\"" +
         root + "report.js\"></script></head><body>\n";
}
const char* kPageEnd = "</body></html>\n";

std::string status_class(std::string_view st) {
  std::string s(st);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return "st-" + s;
}
std::string status_cell(std::string_view st) {
  return "<td class=\"status " + status_class(st) + "\">" + esc(st) + "</td>";
}

// The counts per status as cards (data-status / data-count: what tests read).
std::string counts_cards(const std::map<std::string, std::size_t>& counts, std::size_t total) {
  std::string h = "<div class=\"counts\"><div class=\"count total\" data-status=\"total\" data-count=\"" +
                  std::to_string(total) + "\"><b>" + std::to_string(total) + "</b> cases</div>";
  for (const auto& [st, n] : counts) {
    if (!n) continue;
    h += "<div class=\"count " + status_class(st) + "\" data-status=\"" + esc(st) + "\" data-count=\"" +
         std::to_string(n) + "\"><b>" + std::to_string(n) + "</b> " + esc(st) + "</div>";
  }
  return h + "</div>\n";
}

std::string kv_table(const std::vector<std::pair<std::string, std::string>>& rows, const char* cls = "kv") {
  std::string h = std::string("<table class=\"") + cls + "\">";
  for (const auto& [k, v] : rows) h += "<tr><th>" + esc(k) + "</th><td>" + esc(v) + "</td></tr>";
  return h + "</table>\n";
}

std::string first_violation(const CaseResult& c) {
  if (c.violations.empty()) return c.message;
  const ViolationNote& v = c.violations.front();
  return "(" + std::to_string(v.x) + "," + std::to_string(v.y) + ") " + v.reason + " draw " + std::to_string(v.draw) +
         " primitive " + std::to_string(v.primitive) + ": " + v.bound;
}

// ---- the case page -----------------------------------------------------------------------

std::string case_images(const nlohmann::json& art) {
  const int w = art.value("width", 0), h = art.value("height", 0);
  const bool ref = art.value("reference", false);
  std::string x =
      "<div class=\"viewer\" data-width=\"" + std::to_string(w) + "\" data-height=\"" + std::to_string(h) + "\">";
  x += "<div class=\"toolbar\"><span>view:</span>"
       "<button data-mode=\"grid\" class=\"on\">side by side</button>"
       "<button data-mode=\"flicker\">flicker</button><button data-mode=\"swipe\">swipe</button>"
       "<label>zoom <select class=\"zoom\">";
  // The largest zoom that shows the image about 256 pixels across, by default.
  const int fit = std::max(1, std::min(32, 256 / std::max(1, std::max(w, h))));
  for (int z : {1, 2, 4, 8, 16, 32})
    x += "<option value=\"" + std::to_string(z) + "\"" + (z == fit || (z == 1 && fit < 1) ? " selected" : "") + ">" +
         std::to_string(z) + "x</option>";
  x += "</select></label><label><input type=\"checkbox\" class=\"grid-toggle\" checked> pixel grid (zoom 8x and "
       "up)</label>"
       "</div><div class=\"viewer-body\"><div class=\"views\">";
  const auto view = [&](const char* file, const char* label, const char* extra = "") {
    return std::string("<figure class=\"view ") + extra + "\"><figcaption>" + label +
           "</figcaption><div class=\"px\"><img loading=\"lazy\" decoding=\"async\" src=\"" + file + "\" width=\"" +
           std::to_string(w) + "\" height=\"" + std::to_string(h) + "\" alt=\"" + label +
           "\"><div class=\"mark\"></div></div></figure>";
  };
  x += "<div class=\"mode mode-grid\">";
  x += view("target.png", "target");
  if (ref) x += view("reference.png", "reference");
  x += view("envelope-lo.png", "envelope low");
  x += view("envelope-hi.png", "envelope high");
  x += "<figure class=\"view verdict-view\"><figcaption>verdict map: <span class=\"sw red\"></span>violation "
       "<span class=\"sw yellow\"></span>permitted <span class=\"sw clear\"></span>exact</figcaption>"
       "<div class=\"px\"><img class=\"under\" loading=\"lazy\" src=\"target.png\" width=\"" +
       std::to_string(w) + "\" height=\"" + std::to_string(h) +
       "\" alt=\"\"><img class=\"over\" loading=\"lazy\" src=\"verdict.png\" width=\"" + std::to_string(w) +
       "\" height=\"" + std::to_string(h) + "\" alt=\"verdict map\"><div class=\"mark\"></div></div></figure>";
  x += "</div>";
  if (ref) {
    x +=
        "<div class=\"mode mode-flicker\" hidden><figure class=\"view\"><figcaption>flicker: <b "
        "class=\"which\">target</b>"
        " <button class=\"pause\">pause</button></figcaption><div class=\"px\"><img class=\"flick\" src=\"target.png\" "
        "data-a=\"target.png\" data-b=\"reference.png\" width=\"" +
        std::to_string(w) + "\" height=\"" + std::to_string(h) +
        "\" alt=\"flicker\"><div class=\"mark\"></div></div></figure></div>";
    x += "<div class=\"mode mode-swipe\" hidden><figure class=\"view\"><figcaption>swipe: target left, reference right "
         "<input type=\"range\" class=\"swipe-pos\" min=\"0\" max=\"100\" value=\"50\"></figcaption><div class=\"px "
         "swipe\">"
         "<img class=\"under\" src=\"reference.png\" width=\"" +
         std::to_string(w) + "\" height=\"" + std::to_string(h) +
         "\" alt=\"reference\"><img class=\"over clip\" src=\"target.png\" width=\"" + std::to_string(w) +
         "\" height=\"" + std::to_string(h) + "\" alt=\"target\"><div class=\"mark\"></div></div></figure></div>";
  }
  x += "</div><div id=\"inspector\" class=\"inspector\"><p class=\"hint\">Hover over any image to inspect a pixel; "
       "click to keep it.</p></div></div></div>\n";
  return x;
}

std::string diff_table(const nlohmann::json& art) {
  if (!art.contains("diff")) return "<p>No reference image: no difference statistics.</p>";
  const nlohmann::json& d = art["diff"];
  const auto s = [](const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : num(v.get<double>(), 3); };
  return kv_table(
      {{"max error (LSB)", s(d["max_lsb"])},
       {"mean error (LSB)", s(d["mean_lsb"])},
       {"pixels differing", std::to_string(d.value("differing", 0))},
       {"pixels over " + num(d.value("threshold_lsb", 1.0), 0) + " LSB", std::to_string(d.value("over_threshold", 0))},
       {"PSNR (dB)", s(d["psnr_db"])}},
      "kv diff");
}

std::string violations_table(const CaseResult& c) {
  if (c.violations.empty()) return "";
  std::string h = "<h2>Violations</h2><p>" + std::to_string(c.violation) +
                  " violating pixel(s); the first below (click one to inspect it).</p><table class=\"list violations\">"
                  "<tr><th>pixel</th><th>reason</th><th>draw</th><th>primitive</th><th>bound broken</th></tr>";
  for (const ViolationNote& v : c.violations)
    h += "<tr class=\"goto\" data-x=\"" + std::to_string(v.x) + "\" data-y=\"" + std::to_string(v.y) + "\"><td>(" +
         std::to_string(v.x) + ", " + std::to_string(v.y) + ")</td><td>" + esc(v.reason) + "</td><td>" +
         std::to_string(v.draw) + "</td><td>" + std::to_string(v.primitive) + "</td><td>" + esc(v.bound) + "</td></tr>";
  return h + "</table>\n";
}

// The scene, collapsed; large scenes only linked (the page stays small).
std::string scene_block(const fs::path& folder) {
  constexpr std::uintmax_t kInlineBytes = 200 * 1024;
  const fs::path p = folder / "scene.json";
  if (!fs::exists(p)) return "";
  const std::uintmax_t n = fs::file_size(p);
  std::string h = "<details class=\"scene\"><summary>Scene (" + std::to_string(n) +
                  " bytes, <a href=\"scene.json\">scene.json</a>)</summary>";
  if (n <= kInlineBytes) {
    std::ifstream in(p, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    h += "<pre>" + esc(text) + "</pre>";
  } else {
    h += "<p>Too large to show inline; open scene.json.</p>";
  }
  return h + "</details>\n";
}

void write_case_page(const CasePage& pg, const fs::path& dir) {
  const CaseResult& c = pg.result;
  const fs::path folder = dir / "cases" / pg.slug;
  nlohmann::json art = nlohmann::json::object();
  if (std::ifstream in(folder / "case.json"); in) art = nlohmann::json::parse(in, nullptr, false);
  if (art.is_discarded()) art = nlohmann::json::object();
  std::string h = page_head(c.name + " — " + std::string(to_string(c.status)), "../../");
  h += "<p class=\"crumbs\"><a href=\"../../index.html\">report</a> / case</p>";
  h += "<h1><span class=\"status " + status_class(to_string(c.status)) + "\">" + esc(to_string(c.status)) + "</span> " +
       esc(c.name) + "</h1>\n";
  std::vector<std::pair<std::string, std::string>> rows;
  if (!c.tests.empty()) rows.emplace_back("tests", c.tests);
  if (!c.rule.empty()) rows.emplace_back("rule", c.rule);
  if (c.expected) rows.emplace_back("baseline", std::string(to_string(*c.expected)));
  if (!c.known_failure.empty()) rows.emplace_back("known failure (baseline)", c.known_failure);
  if (!c.explained_by.empty()) rows.emplace_back("explained by", c.explained_by);
  if (!c.message.empty()) rows.emplace_back("message", c.message);
  rows.emplace_back("pixels", std::to_string(c.exact) + " exact, " + std::to_string(c.permitted) + " permitted, " +
                                  std::to_string(c.violation) + " violation");
  if (!c.reasons.empty()) rows.emplace_back("reasons", joined(c.reasons));
  if (!c.family.empty()) rows.emplace_back("envelope", tightness_line(c.covered, c.tight) + " (" + c.family + ")");
  rows.emplace_back("features", joined(c.features));
  rows.emplace_back("time",
                    num(c.seconds) + " s (render " + num(c.render_seconds) + ", judge " + num(c.judge_seconds) + ")");
  if (!c.path.empty()) rows.emplace_back("scene file", c.path);
  for (const auto& f : pg.facts) rows.push_back(f);
  h += kv_table(rows);
  if (!pg.links.empty()) {
    h += "<p class=\"links\">";
    for (const auto& [label, href] : pg.links) h += "<a href=\"" + esc(href) + "\">" + esc(label) + "</a> ";
    h += "</p>";
  }
  if (!pg.reproduce.empty()) h += "<h2>Reproduce</h2><pre class=\"cmd\">" + esc(pg.reproduce) + "</pre>\n";
  if (!c.stderr_tail.empty())
    h += "<h2>Target's standard error</h2><pre class=\"stderr\">" + esc(c.stderr_tail) + "</pre>\n";
  if (art.contains("width")) {
    h += "<h2>Images</h2>" + case_images(art);
    h += "<h2>Difference from the reference</h2>" + diff_table(art);
    h += "<script id=\"case-data\" type=\"application/json\">" + script_json(art) + "</script>\n";
  } else if (c.status != Status::skip && !c.bad_input && c.status != Status::crash && c.status != Status::timeout) {
    h += "<p class=\"noimages\">No images were saved for this case (the run had no --report; "
         "<code>rasterproof report</code> renders the cases that did not pass).</p>";
  }
  h += violations_table(c);
  h += scene_block(folder);
  write_file(folder / "index.html", h + kPageEnd);
}

// ---- the index ---------------------------------------------------------------------------

struct Row {
  std::string name, href, status, what, dist;
  double seconds = 0;
  std::uint64_t violation = 0;
};

std::string rows_table(const std::vector<const Row*>& rows, const std::string& root, bool with_dist) {
  std::string h = "<table class=\"list cases\"><tr><th>case</th><th>status</th>";
  if (with_dist) h += "<th>distribution</th>";
  h += "<th>violations</th><th>seconds</th><th>first violation / signature / message</th></tr>";
  for (const Row* r : rows) {
    const std::string name =
        r->href.empty() ? esc(r->name) : "<a href=\"" + root + esc(r->href) + "\">" + esc(r->name) + "</a>";
    h += "<tr><td>" + name + "</td>" + status_cell(r->status);
    if (with_dist) h += "<td>" + esc(r->dist) + "</td>";
    h += "<td>" + std::to_string(r->violation) + "</td><td>" + num(r->seconds) + "</td><td class=\"what\">" +
         esc(r->what) + "</td></tr>";
  }
  return h + "</table>\n";
}

// cases-N.html: every row, kCasesPerListPage a page; returns the pages' links for the index.
std::string write_list_pages(const std::vector<Row>& rows, const fs::path& dir, bool with_dist) {
  const std::size_t pages = std::max<std::size_t>(1, (rows.size() + kCasesPerListPage - 1) / kCasesPerListPage);
  std::string links = "<p class=\"pages\">All cases: ";
  for (std::size_t p = 0; p < pages; ++p) {
    const std::size_t a = p * kCasesPerListPage, b = std::min(rows.size(), a + kCasesPerListPage);
    const std::string file = "cases-" + std::to_string(p + 1) + ".html";
    std::vector<const Row*> part;
    for (std::size_t i = a; i < b; ++i) part.push_back(&rows[i]);
    std::string h = page_head("cases " + std::to_string(a + 1) + "-" + std::to_string(b), "");
    h += "<p class=\"crumbs\"><a href=\"index.html\">report</a> / cases " + std::to_string(a + 1) + "-" +
         std::to_string(b) + " of " + std::to_string(rows.size()) + "</p>";
    h += rows_table(part, "", with_dist);
    write_file(dir / file, h + kPageEnd);
    links += "<a href=\"" + file + "\">" + std::to_string(a + 1) + "-" + std::to_string(b) + "</a> ";
  }
  return links + "</p>\n";
}

void write_assets(const fs::path& dir) {
  write_file(dir / "report.css", kReportCss);
  write_file(dir / "report.js", kReportJs);
}

std::string slowest(std::vector<const Row*> rows, std::size_t n) {
  std::sort(rows.begin(), rows.end(), [](const Row* a, const Row* b) { return a->seconds > b->seconds; });
  rows.resize(std::min(rows.size(), n));
  return "<h2>Slowest cases</h2>" + rows_table(rows, "", false);
}

std::string feature_table(const std::map<std::string, std::map<std::string, std::size_t>>& by_feature) {
  std::set<std::string> statuses;
  for (const auto& [f, m] : by_feature)
    for (const auto& [st, n] : m) statuses.insert(st);
  std::string h = "<h2>Per feature</h2><table class=\"list features\"><tr><th>feature</th><th>cases</th>";
  for (const std::string& st : statuses) h += "<th>" + esc(st) + "</th>";
  h += "</tr>";
  for (const auto& [f, m] : by_feature) {
    std::size_t total = 0;
    for (const auto& [st, n] : m) total += n;
    h += "<tr><td>" + esc(f) + "</td><td>" + std::to_string(total) + "</td>";
    for (const std::string& st : statuses) {
      const auto it = m.find(st);
      h += "<td" + std::string(it != m.end() && is_regression(*status_from_string(st)) ? " class=\"bad\"" : "") + ">" +
           (it == m.end() ? "" : std::to_string(it->second)) + "</td>";
    }
    h += "</tr>";
  }
  return h + "</table>\n";
}

// One family's row of the tightness figure: covered pixels, the tight share and its bar (an
// SVG of kBarPx, the tight part filled; no inline style, which the page's policy forbids).
std::string tightness_row(const std::string& family, const nlohmann::json& c) {
  constexpr int kBarPx = 200;
  const std::uint64_t covered = c.value("covered_pixels", std::uint64_t{0});
  const double share = covered ? double(c.value("tight_pixels", std::uint64_t{0})) / double(covered) : 0.0;
  const int filled = int(share * kBarPx + 0.5);
  return "<tr data-family=\"" + esc(family) + "\" data-covered=\"" + std::to_string(covered) +
         "\" data-tight-share=\"" + num(share, 4) + "\"><td>" + esc(family) + "</td><td>" + std::to_string(covered) +
         "</td><td>" + (covered ? num(100 * share, 1) + "%" : "-") + "</td><td><svg class=\"bar\" width=\"" +
         std::to_string(kBarPx) + "\" height=\"12\"><rect class=\"bar-all\" width=\"" + std::to_string(kBarPx) +
         "\" height=\"12\"/><rect class=\"bar-tight\" width=\"" + std::to_string(filled) +
         "\" height=\"12\"/></svg></td></tr>";
}

// The envelope's tightness (results' "envelope": reports::Tightness::to_json): in all and per
// family, the share of covered pixels within 1 LSB of the format's quantisation.
std::string tightness_figure(const nlohmann::json& e) {
  if (!e.is_object() || e.value("by_family", nlohmann::json::object()).empty()) return "";
  std::string h =
      "<h2>Envelope tightness</h2><p>Covered pixels whose envelope is at most 1 LSB wider than the format's own "
      "quantisation (docs/oracles.md, Envelope width).</p><table class=\"list tightness\"><tr><th>family</th>"
      "<th>covered pixels</th><th>tight</th><th></th></tr>";
  h += tightness_row("all", e);
  for (const auto& [family, c] : e["by_family"].items()) h += tightness_row(family, c);
  return h + "</table>\n";
}

}  // namespace

std::string check_command(const RunResults& r, const std::string& scene_path) {
  std::string c;
  for (const std::string& e : r.env) c += e + " ";
  c += "rasterproof check " + scene_path + " --target " + (r.target.empty() ? "reference" : r.target);
  for (const std::string& f : r.inject) c += " --inject " + f;
  // The profile by name where it is not the target's own (--profile spec, or reference on a
  // target whose own profile is another).
  if (r.profile == "spec" || (r.profile == "reference" && r.target != "reference")) c += " --profile " + r.profile;
  return c;
}

void write_run_report(const RunResults& r, const fs::path& dir, const std::vector<CasePage>& pages) {
  write_assets(dir);
  std::map<std::string, const CasePage*> page_of;
  for (const CasePage& p : pages) {
    write_case_page(p, dir);
    page_of[p.result.name] = &p;
  }
  std::vector<Row> rows;
  std::map<std::string, std::size_t> counts;
  std::map<std::string, std::map<std::string, std::size_t>> by_feature;
  for (const CaseResult& c : r.cases) {
    const std::string st(to_string(c.status));
    ++counts[st];
    for (const std::string& f : c.features) ++by_feature[f][st];
    const auto it = page_of.find(c.name);
    const std::string known = !c.known_failure.empty() ? c.known_failure : c.explained_by;
    rows.push_back({c.name, it == page_of.end() ? "" : "cases/" + it->second->slug + "/index.html", st,
                    (known.empty() ? "" : "[" + known + "] ") + first_violation(c), "", c.seconds, c.violation});
  }
  std::string h = page_head("rasterproof: " + r.suite + " on " + r.target_name, "");
  h += "<h1>rasterproof report</h1>\n";
  h += kv_table({{"suite", r.suite},
                 {"target", r.target + (r.target_name.empty() ? "" : " (" + r.target_name + ")")},
                 {"profile", r.profile},
                 {"faults injected", joined(r.inject)},
                 {"environment", joined(r.env, " ")},
                 {"shard", std::to_string(r.shard_index) + "/" + std::to_string(r.shard_count)},
                 {"wall time", num(r.wall_seconds, 1) + " s, " + std::to_string(r.jobs) + " job(s)"},
                 {"command", r.command}});
  h += counts_cards(counts, r.cases.size());
  for (const std::string& w : r.warnings) h += "<p class=\"warning\">" + esc(w) + "</p>";
  std::vector<const Row*> regressions, expected, all;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    all.push_back(&rows[i]);
    if (is_regression(r.cases[i].status))
      regressions.push_back(&rows[i]);
    else if (r.cases[i].status == Status::expected_fail || r.cases[i].status == Status::flake)
      expected.push_back(&rows[i]);
  }
  h += "<h2 id=\"regressions\">Regressions (" + std::to_string(regressions.size()) + ")</h2>";
  h += regressions.empty() ? "<p class=\"good\">Nothing regressed.</p>" : rows_table(regressions, "", false);
  if (!expected.empty())
    h += "<h2>Expected failures and flakes (" + std::to_string(expected.size()) + ")</h2>" +
         rows_table(expected, "", false);
  h += tightness_figure(tightness(r.cases).to_json());
  h += feature_table(by_feature);
  h += slowest(all, 10);
  h += write_list_pages(rows, dir, false);
  write_file(dir / "index.html", h + kPageEnd);
}

namespace {

std::string campaign_tables(const nlohmann::json& res, const std::map<std::string, std::string>& page_of_sig) {
  std::string h;
  const nlohmann::json run = res.value("this_run", nlohmann::json::object());
  const nlohmann::json sec = res.value("seconds", nlohmann::json::object());
  h += "<h2>Throughput</h2>" +
       kv_table(
           {{"cases (this run)", std::to_string(run.value("cases", 0))},
            {"wall time (this run)", num(run.value("wall_seconds", 0.0), 1) + " s"},
            {"cases per second", num(run.value("cases_per_second", 0.0), 1)},
            {"time in workers", "generate " + num(sec.value("generate", 0.0), 2) + " s, render " +
                                    num(sec.value("render", 0.0), 2) + " s, judge " + num(sec.value("judge", 0.0), 2) +
                                    " s, reduce " + num(sec.value("reduce", 0.0), 2) + " s"}});
  const nlohmann::json& fails = res.value("failures", nlohmann::json::array());
  h += "<h2 id=\"regressions\">New signatures (" + std::to_string(fails.size()) + ")</h2>";
  if (fails.empty()) {
    h += "<p class=\"good\">No failure that a known failure does not explain.</p>";
  } else {
    h += "<table class=\"list signatures\"><tr><th>signature</th><th>cases</th><th>first "
         "case</th><th>reduction</th></tr>";
    for (const nlohmann::json& f : fails) {
      const std::string sig = f.value("signature", "");
      const auto it = page_of_sig.find(sig);
      const std::string first = "case " + std::to_string(f.value("first_case", 0)) + " (seed " +
                                std::to_string(f.value("seed", 0)) + ", " + f.value("dist", "") + ")";
      std::string red;
      if (f.contains("reduction") && f["reduction"].contains("size_after"))
        red = f["reduction"].value("size_before", "") + " -> " + f["reduction"].value("size_after", "") + " in " +
              std::to_string(f["reduction"].value("tests", 0)) + " tests";
      h += "<tr><td class=\"what\">" + esc(sig) + "</td><td>" + std::to_string(f.value("count", 0)) + "</td><td>" +
           (it == page_of_sig.end() ? esc(first) : "<a href=\"" + esc(it->second) + "\">" + esc(first) + "</a>") +
           "</td><td>" + esc(red) + "</td></tr>";
    }
    h += "</table>\n";
  }
  const nlohmann::json& known = res.value("known_failures", nlohmann::json::object());
  if (!known.empty()) {
    h += "<h2>Explained by known failures</h2><table class=\"list known\"><tr><th>known "
         "failure</th><th>cases</th><th>first case</th></tr>";
    for (const auto& [id, n] : known.items()) {
      const auto it = page_of_sig.find("known: " + id);
      h += "<tr><td>" + esc(id) + "</td><td>" + n.dump() + "</td><td>" +
           (it == page_of_sig.end() ? "" : "<a href=\"" + esc(it->second) + "\">page</a>") + "</td></tr>";
    }
    h += "</table>\n";
  }
  return h;
}

std::string coverage_table(const nlohmann::json& cov) {
  if (!cov.is_object()) return "";
  const nlohmann::json features = cov.value("features", nlohmann::json::object());
  const nlohmann::json values = cov.value("values", nlohmann::json::object());
  const nlohmann::json pairs = cov.value("pairs", nlohmann::json::object());
  std::string h = "<h2>Coverage</h2>";
  h += kv_table(
      {{"features", std::to_string(features.size())},
       {"state values", std::to_string(values.value("covered", 0)) + " of " + std::to_string(values.value("total", 0))},
       {"pairs of state values",
        std::to_string(pairs.value("covered", 0)) + " of " + std::to_string(pairs.value("total", 0))}});
  h += "<details><summary>cases per feature</summary><table class=\"list\"><tr><th>feature</th><th>cases</th></tr>";
  for (const auto& [f, n] : features.items()) h += "<tr><td>" + esc(f) + "</td><td>" + n.dump() + "</td></tr>";
  return h + "</table></details>\n";
}

// With faults injected: whether the campaign found them, and how soon (docs/fuzzing.md).
std::string fault_sensitivity(const nlohmann::json& res, const std::vector<nlohmann::json>& cases) {
  const std::vector<std::string> inject = res.value("inject", std::vector<std::string>{});
  if (inject.empty()) return "";
  const nlohmann::json* first = nullptr;
  std::size_t failing = 0;
  for (const nlohmann::json& c : cases) {
    if (!c.contains("signature") || c.contains("explained_by")) continue;
    ++failing;
    if (!first || c.value("t", 0.0) < first->value("t", 0.0)) first = &c;
  }
  std::string h =
      "<h2>Fault sensitivity</h2><table class=\"list faults\"><tr><th>fault injected</th><th>found</th>"
      "<th>unexplained failing cases</th><th>first found</th></tr>";
  for (const std::string& f : inject)
    h += "<tr><td>" + esc(f) + "</td><td>" + (first ? "yes" : "no") + "</td><td>" + std::to_string(failing) +
         "</td><td>" +
         (first ? "case " + std::to_string(first->value("case", 0)) + " after " + num(first->value("t", 0.0), 2) + " s"
                : "") +
         "</td></tr>";
  return h + "</table>\n";
}

}  // namespace

void write_campaign_report(const nlohmann::json& res, const std::vector<nlohmann::json>& cases, const fs::path& dir,
                           const std::vector<CasePage>& pages) {
  write_assets(dir);
  std::map<std::string, std::string> page_of_sig;  // signature (or "known: ID") -> page
  std::map<std::uint64_t, std::string> page_of_case;
  for (const CasePage& p : pages) {
    write_case_page(p, dir);
    for (const auto& [k, v] : p.facts) {
      if (k == "signature" && !page_of_sig.count(v)) page_of_sig[v] = "cases/" + p.slug + "/index.html";
      if (k == "known failure" && !page_of_sig.count("known: " + v))
        page_of_sig["known: " + v] = "cases/" + p.slug + "/index.html";
      if (k == "case") page_of_case[std::stoull(v)] = "cases/" + p.slug + "/index.html";
    }
  }
  std::vector<const nlohmann::json*> order;
  for (const nlohmann::json& c : cases) order.push_back(&c);
  std::sort(order.begin(), order.end(), [](const nlohmann::json* a, const nlohmann::json* b) {
    return a->value("case", std::uint64_t{0}) < b->value("case", std::uint64_t{0});
  });
  std::vector<Row> rows;
  std::map<std::string, std::size_t> counts;
  for (const nlohmann::json* cp : order) {
    const nlohmann::json& c = *cp;
    const std::uint64_t k = c.value("case", std::uint64_t{0});
    ++counts[c.value("status", "?")];
    std::string what = c.value("explained_by", "");
    what = what.empty() ? c.value("signature", c.value("message", "")) : "known: " + what;
    const auto it = page_of_case.find(k);
    rows.push_back({"case " + std::to_string(k) + " (seed " + std::to_string(c.value("seed", 0)) + ")",
                    it == page_of_case.end() ? "" : it->second, c.value("status", "?"), what, c.value("dist", ""),
                    c.value("seconds", 0.0), c.value("violation", std::uint64_t{0})});
  }
  std::string h = page_head("rasterproof campaign on " + res.value("target", std::string()), "");
  h += "<h1>rasterproof campaign report</h1>\n";
  h += kv_table({{"target", res.value("target", "")},
                 {"profile", res.value("profile", "")},
                 {"distribution", res.value("dist", "")},
                 {"seed", std::to_string(res.value("seed", 0))},
                 {"shard", res.value("shard", "")},
                 {"faults injected", joined(res.value("inject", std::vector<std::string>{}))},
                 {"environment", joined(res.value("env", std::vector<std::string>{}), " ")},
                 {"command", res.value("command", "")}});
  h += counts_cards(counts, cases.size());
  h += campaign_tables(res, page_of_sig);
  h += tightness_figure(res.value("envelope", nlohmann::json()));
  h += fault_sensitivity(res, cases);
  h += coverage_table(res.value("coverage", nlohmann::json()));
  std::vector<const Row*> all;
  for (const Row& r : rows) all.push_back(&r);
  h += slowest(all, 10);
  h += write_list_pages(rows, dir, true);
  write_file(dir / "index.html", h + kPageEnd);
}

}  // namespace rasterproof::reports
