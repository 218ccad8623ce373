#include "bench/lib/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

namespace rasterproof::bench {

namespace {

constexpr double kWidth = 720, kHeight = 440;
constexpr double kLeft = 84, kRight = 230, kTop = 40, kBottom = 56;  // margins (px); legend on the right
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                    "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

std::string escape(const std::string& s) { return xml_escape(s); }

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// One axis: its data range and the map to pixels.
struct Axis {
  bool log = false;
  double lo = 0, hi = 1;  // in data units (log axes: positive)
  double p0 = 0, p1 = 1;  // pixel positions of lo and hi
  double t(double v) const { return log ? std::log10(v) : v; }
  double px(double v) const {
    const double a = t(lo), b = t(hi);
    return p0 + (t(v) - a) / (b - a) * (p1 - p0);
  }
};

// The range of the values `vs` on an axis: logarithmic axes span whole decades over the
// positive values, linear ones start at zero when every value is positive and small.
Axis make_axis(std::vector<double> vs, bool log, double p0, double p1) {
  Axis a;
  a.log = log, a.p0 = p0, a.p1 = p1;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool zeros = false;
  for (double v : vs) {
    zeros = zeros || (log && v <= 0);
    if (!std::isfinite(v) || (log && v <= 0)) continue;
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) lo = log ? 1 : 0, hi = log ? 10 : 1;
  if (log) {
    lo = std::pow(10, std::floor(std::log10(lo)));
    hi = std::pow(10, std::ceil(std::log10(hi)));
    if (hi <= lo) hi = lo * 10;
    if (zeros) lo /= 10;  // a decade below the smallest value: the zeros' markers sit apart
  } else {
    if (lo > 0 && lo < hi * 0.5) lo = 0;
    if (hi <= lo) hi = lo + 1;
    const double pad = (hi - lo) * 0.05;
    hi += pad;
    if (lo != 0) lo -= pad;
  }
  a.lo = lo, a.hi = hi;
  return a;
}

std::vector<double> ticks(const Axis& a) {
  std::vector<double> t;
  if (a.log) {
    for (double v = a.lo; v <= a.hi * 1.0001; v *= 10) t.push_back(v);
    return t;
  }
  const double span = a.hi - a.lo, raw = span / 6, mag = std::pow(10, std::floor(std::log10(raw)));
  const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
  for (double v = std::ceil(a.lo / step) * step; v <= a.hi + step * 1e-9; v += step)
    t.push_back(std::abs(v) < step * 1e-9 ? 0 : v);
  return t;
}

std::string tick_text(double v, bool log) {
  char b[32];
  if (log) {
    const int e = int(std::lround(std::log10(v)));
    if (e >= -2 && e <= 4)
      std::snprintf(b, sizeof b, "%g", v);
    else
      std::snprintf(b, sizeof b, "1e%d", e);
  } else {
    std::snprintf(b, sizeof b, "%g", v);
  }
  return b;
}

void draw_axes(std::ostringstream& o, const Plot& p, const Axis& x, const Axis& y) {
  o << "<rect x='" << num(kLeft) << "' y='" << num(kTop) << "' width='" << num(kWidth - kLeft - kRight) << "' height='"
    << num(kHeight - kTop - kBottom) << "' fill='none' stroke='#444'/>\n";
  for (double v : ticks(x)) {
    const double px = x.px(v);
    o << "<line x1='" << num(px) << "' y1='" << num(kTop) << "' x2='" << num(px) << "' y2='" << num(kHeight - kBottom)
      << "' stroke='#ddd'/>\n<text x='" << num(px) << "' y='" << num(kHeight - kBottom + 16)
      << "' text-anchor='middle'>" << tick_text(v, x.log) << "</text>\n";
  }
  for (double v : ticks(y)) {
    const double py = y.px(v);
    o << "<line x1='" << num(kLeft) << "' y1='" << num(py) << "' x2='" << num(kWidth - kRight) << "' y2='" << num(py)
      << "' stroke='#ddd'/>\n<text x='" << num(kLeft - 6) << "' y='" << num(py + 4) << "' text-anchor='end'>"
      << tick_text(v, y.log) << "</text>\n";
  }
  o << "<text x='" << num((kLeft + kWidth - kRight) / 2) << "' y='" << num(kHeight - 14) << "' text-anchor='middle'>"
    << escape(p.x_label) << (x.log ? " (log)" : "") << "</text>\n";
  o << "<text transform='translate(18," << num((kTop + kHeight - kBottom) / 2) << ") rotate(-90)' text-anchor='middle'>"
    << escape(p.y_label) << (y.log ? " (log)" : "") << "</text>\n";
  o << "<text x='" << num(kWidth / 2) << "' y='22' text-anchor='middle' font-weight='bold'>" << escape(p.title)
    << "</text>\n";
}

// A point's pixel position; `floor` when a log axis cannot show its value (<= 0).
struct Placed {
  double x = 0, y = 0;
  bool floor = false, ok = true;
};

Placed place(const Point& q, const Axis& x, const Axis& y) {
  Placed p;
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || (x.log && q.x <= 0)) return p.ok = false, p;
  p.x = x.px(q.x);
  if (y.log && q.y <= 0)
    p.y = y.p0, p.floor = true;
  else
    p.y = y.px(q.y);
  return p;
}

void draw_series(std::ostringstream& o, const Series& s, const char* colour, const Axis& x, const Axis& y,
                 bool label_floor) {
  std::string path;
  for (const auto& q : s.points) {
    const Placed p = place(q, x, y);
    if (!p.ok) continue;
    path += (path.empty() ? "M" : " L") + num(p.x) + " " + num(p.y);
  }
  if (s.joined && !path.empty())
    o << "<path d='" << path << "' fill='none' stroke='" << colour << "' stroke-width='1.5'/>\n";
  for (const auto& q : s.points) {
    const Placed p = place(q, x, y);
    if (!p.ok) continue;
    if (p.floor)
      o << "<path d='M" << num(p.x - 5) << " " << num(p.y - 9) << " L" << num(p.x + 5) << " " << num(p.y - 9) << " L"
        << num(p.x) << " " << num(p.y - 1) << " Z' fill='" << colour << "'><title>" << escape(s.name) << ": "
        << escape(q.label) << " (0)</title></path>\n";
    else
      o << "<circle cx='" << num(p.x) << "' cy='" << num(p.y) << "' r='3.5' fill='" << colour << "'><title>"
        << escape(s.name) << ": " << escape(q.label) << "</title></circle>\n";
    // Points on the floor keep their label in the tooltip only where many zeros would overprint;
    // a label that would run into the legend ends at its point instead.
    const std::string text = p.floor ? q.label + " (0)" : q.label;
    const bool left = p.x + 6 + 5.5 * double(text.size()) > kWidth - kRight;
    if (!q.label.empty() && (!p.floor || label_floor))
      o << "<text x='" << num(left ? p.x - 6 : p.x + 6) << "' y='" << num(p.y - 6) << "'"
        << (left ? " text-anchor='end'" : "") << " font-size='10' fill='" << colour << "'>" << escape(text)
        << "</text>\n";
  }
}

void draw_legend(std::ostringstream& o, const Plot& p, bool floor) {
  double yy = kTop + 10;
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const char* c = kColours[i % std::size(kColours)];
    o << "<rect x='" << num(kWidth - kRight + 14) << "' y='" << num(yy - 8) << "' width='10' height='10' fill='" << c
      << "'/>\n<text x='" << num(kWidth - kRight + 30) << "' y='" << num(yy + 1) << "'>" << escape(p.series[i].name)
      << "</text>\n";
    yy += 18;
  }
  if (floor)
    o << "<text x='" << num(kWidth - kRight + 14) << "' y='" << num(yy + 6) << "' font-size='11'>"
      << "&#9660; on the axis: zero</text>\n";
}

}  // namespace

std::string svg_plot(const Plot& p) {
  std::vector<double> xs, ys;
  for (const auto& s : p.series)
    for (const auto& q : s.points) xs.push_back(q.x), ys.push_back(q.y);
  const Axis x = make_axis(xs, p.log_x, kLeft, kWidth - kRight);
  const Axis y = make_axis(ys, p.log_y, kHeight - kBottom, kTop);
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << num(kWidth) << "' height='" << num(kHeight)
    << "' viewBox='0 0 " << num(kWidth) << " " << num(kHeight)
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  draw_axes(o, p, x, y);
  int floors = 0;
  for (const auto& s : p.series)
    for (const auto& q : s.points) floors += p.log_y && q.y <= 0;
  for (std::size_t i = 0; i < p.series.size(); ++i)
    draw_series(o, p.series[i], kColours[i % std::size(kColours)], x, y, floors <= 4);
  draw_legend(o, p, floors > 0);
  o << "</svg>\n";
  return o.str();
}

}  // namespace rasterproof::bench
