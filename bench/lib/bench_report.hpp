// The results of `rasterproof bench`: sections of tables and plots, and their JSON and Markdown.
//
// A Section is one experiment's output: what it measures, the command that reproduces it, its
// tables (every figure of the run) and its plots (time against error, drawn by svg_plot.hpp).
// Every figure of one `rasterproof bench` run is measured in that run, on the same machine.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rasterproof::bench {

// A table cell: a number (printed with `digits` significant digits in Markdown) or a text.
struct Cell {
  nlohmann::json value;
  Cell(double v) : value(v) {}                    // NOLINT: cells are written as plain values
  Cell(int v) : value(v) {}                       // NOLINT
  Cell(std::int64_t v) : value(v) {}              // NOLINT
  Cell(std::uint64_t v) : value(v) {}             // NOLINT
  Cell(std::string v) : value(std::move(v)) {}    // NOLINT
  Cell(const char* v) : value(std::string(v)) {}  // NOLINT
};

struct Table {
  std::string title;
  std::vector<std::string> columns;  // with units: "time (ms)", "max error (LSB)"
  std::vector<std::vector<Cell>> rows;
};

struct Point {
  double x = 0, y = 0;
  std::string label;  // printed beside the point (may be empty)
};

struct Series {
  std::string name;
  std::vector<Point> points;
  bool joined = true;  // a line through the points in order; else markers only
};

struct Plot {
  std::string file;  // SVG file name inside the output folder
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<Series> series;
};

struct Section {
  std::string id, title;
  std::string about;    // what is measured, against what truth (Markdown)
  std::string command;  // the command that reproduces this section alone
  std::vector<Table> tables;
  std::vector<Plot> plots;
  std::vector<std::string> findings;  // one line each: what the figures show
  std::string skipped;                // non-empty: why the section was not measured
};

struct Run {
  std::string version, date, machine;
  bool quick = false;
  bool interrupted = false;  // stopped before its last section: the sections measured are kept
  double seconds = 0;        // wall time of the whole run
  std::vector<Section> sections;
};

nlohmann::json to_json(const Run& r);
// The Markdown report: one heading per section, its command, tables and plot images.
std::string to_markdown(const Run& r);
// A number in Markdown: `digits` significant digits, no exponent between 1e-3 and 1e6.
std::string format_number(double v, int digits = 3);
// Text for XML and HTML: < > & " escaped.
std::string xml_escape(const std::string& s);

}  // namespace rasterproof::bench
