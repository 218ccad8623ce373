#include "bench/lib/bench_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace rasterproof::bench {

namespace {

nlohmann::json table_json(const Table& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : t.rows) {
    nlohmann::json r = nlohmann::json::object();
    for (std::size_t c = 0; c < row.size() && c < t.columns.size(); ++c) r[t.columns[c]] = row[c].value;
    rows.push_back(r);
  }
  return {{"title", t.title}, {"columns", t.columns}, {"rows", rows}};
}

nlohmann::json plot_json(const Plot& p) {
  nlohmann::json series = nlohmann::json::array();
  for (const auto& s : p.series) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& q : s.points) pts.push_back({{"x", q.x}, {"y", q.y}, {"label", q.label}});
    series.push_back({{"name", s.name}, {"points", pts}});
  }
  return {{"file", p.file},   {"title", p.title}, {"x", p.x_label},  {"y", p.y_label},
          {"log_x", p.log_x}, {"log_y", p.log_y}, {"series", series}};
}

std::string cell_text(const Cell& c) {
  if (c.value.is_string()) return c.value.get<std::string>();
  if (c.value.is_number_integer()) return c.value.dump();
  if (c.value.is_number()) return format_number(c.value.get<double>());
  return c.value.dump();
}

void markdown_table(std::ostringstream& o, const Table& t) {
  if (!t.title.empty()) o << "**" << t.title << "**\n\n";
  o << "|";
  for (const auto& c : t.columns) o << " " << c << " |";
  o << "\n|";
  for (std::size_t i = 0; i < t.columns.size(); ++i) o << "---|";
  o << "\n";
  for (const auto& row : t.rows) {
    o << "|";
    for (const auto& c : row) o << " " << cell_text(c) << " |";
    o << "\n";
  }
  o << "\n";
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

std::string format_number(double v, int digits) {
  if (!std::isfinite(v)) return v != v ? "NaN" : (v > 0 ? "inf" : "-inf");
  if (v == std::floor(v) && std::abs(v) < 1e9) {
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", v);
    return b;
  }
  char b[48];
  const double a = std::abs(v);
  if (a != 0 && (a < 1e-3 || a >= 1e6))
    std::snprintf(b, sizeof b, "%.*e", digits - 1, v);
  else
    std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

nlohmann::json to_json(const Run& r) {
  nlohmann::json sections = nlohmann::json::array();
  for (const auto& s : r.sections) {
    nlohmann::json tables = nlohmann::json::array(), plots = nlohmann::json::array();
    for (const auto& t : s.tables) tables.push_back(table_json(t));
    for (const auto& p : s.plots) plots.push_back(plot_json(p));
    nlohmann::json j = {{"id", s.id},       {"title", s.title}, {"about", s.about},      {"command", s.command},
                        {"tables", tables}, {"plots", plots},   {"findings", s.findings}};
    if (!s.skipped.empty()) j["skipped"] = s.skipped;
    sections.push_back(j);
  }
  return {{"rasterproof", r.version}, {"date", r.date},       {"machine", r.machine},        {"quick", r.quick},
          {"seconds", r.seconds},     {"sections", sections}, {"interrupted", r.interrupted}};
}

std::string to_markdown(const Run& r) {
  std::ostringstream o;
  o << "# rasterproof bench" << (r.quick ? " --quick" : "") << "\n\n";
  o << "rasterproof " << r.version << ", " << r.date << ", " << r.machine << "; the run took "
    << format_number(r.seconds) << " s. Every figure below was measured in this run.\n\n";
  if (r.interrupted) o << "**The run was stopped before its last section.**\n\n";
  for (const auto& s : r.sections) {
    o << "## " << s.title << "\n\n";
    if (!s.skipped.empty()) {
      o << "Not measured: " << s.skipped << "\n\n";
      continue;
    }
    o << s.about << "\n\n";
    o << "Reproduce: `" << s.command << "`\n\n";
    for (const auto& t : s.tables) markdown_table(o, t);
    for (const auto& p : s.plots) o << "![" << p.title << "](" << p.file << ")\n\n";
    for (const auto& f : s.findings) o << "- " << f << "\n";
    if (!s.findings.empty()) o << "\n";
  }
  return o.str();
}

}  // namespace rasterproof::bench
