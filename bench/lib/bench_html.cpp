#include "bench/lib/bench_html.hpp"

#include <sstream>

namespace rasterproof::bench {

namespace {

std::string esc(const std::string& s) { return xml_escape(s); }

// Markdown's `code` spans of an about text as <code>, the rest escaped.
std::string inline_code(const std::string& s) {
  std::string o;
  bool in = false;
  std::string run;
  for (char c : s) {
    if (c == '`') {
      o += in ? "<code>" + esc(run) + "</code>" : esc(run);
      run.clear();
      in = !in;
    } else {
      run += c;
    }
  }
  return o + esc(run);
}

std::string cell_html(const Cell& c) {
  if (c.value.is_string()) return esc(c.value.get<std::string>());
  if (c.value.is_number_integer()) return c.value.dump();
  if (c.value.is_number()) return format_number(c.value.get<double>());
  return esc(c.value.dump());
}

void table_html(std::ostringstream& o, const Table& t) {
  o << "<table>";
  if (!t.title.empty()) o << "<caption>" << esc(t.title) << "</caption>";
  o << "<tr>";
  for (const auto& c : t.columns) o << "<th>" << esc(c) << "</th>";
  o << "</tr>\n";
  for (const auto& row : t.rows) {
    o << "<tr>";
    for (const auto& c : row) o << (c.value.is_string() ? "<td>" : "<td class='n'>") << cell_html(c) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;margin:1em 0;font-size:13px}caption{text-align:left;font-weight:bold;"
    "margin-bottom:.3em}th,td{border:1px solid #ccc;padding:3px 8px}th{background:#f3f3f3}td.n{text-align:right;"
    "font-variant-numeric:tabular-nums}code{background:#f3f3f3;padding:1px 4px}img{max-width:100%;"
    "border:1px solid #eee}section{border-top:2px solid #ddd;margin-top:2em}.skip{color:#a60}";

}  // namespace

std::string to_html(const Run& r) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>rasterproof bench</title><style>" << kStyle
    << "</style></head><body>\n<h1>rasterproof bench" << (r.quick ? " --quick" : "") << "</h1>\n<p>rasterproof "
    << esc(r.version) << ", " << esc(r.date) << ", " << esc(r.machine) << "; the run took " << format_number(r.seconds)
    << " s. Every figure on this page was measured in this run; each section names the command that measures it "
       "alone.</p>\n"
    << (r.interrupted ? "<p class='skip'>The run was stopped before its last section.</p>\n" : "") << "<ul>";
  for (const auto& s : r.sections) o << "<li><a href='#" << esc(s.id) << "'>" << esc(s.title) << "</a></li>";
  o << "</ul>\n";
  for (const auto& s : r.sections) {
    o << "<section id='" << esc(s.id) << "'><h2>" << esc(s.title) << "</h2>\n";
    if (!s.skipped.empty()) {
      o << "<p class='skip'>Not measured: " << esc(s.skipped) << "</p></section>\n";
      continue;
    }
    o << "<p>" << inline_code(s.about) << "</p>\n<p>Reproduce: <code>" << esc(s.command) << "</code></p>\n";
    for (const auto& t : s.tables) table_html(o, t);
    for (const auto& p : s.plots) o << "<p><img src='" << esc(p.file) << "' alt='" << esc(p.title) << "'></p>\n";
    if (!s.findings.empty()) {
      o << "<ul>";
      for (const auto& f : s.findings) o << "<li>" << esc(f) << "</li>";
      o << "</ul>\n";
    }
    o << "</section>\n";
  }
  o << "</body></html>\n";
  return o.str();
}

}  // namespace rasterproof::bench
