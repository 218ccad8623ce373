#include "reports/junit.hpp"

#include <cstdio>

namespace rasterproof::reports {

std::string xml_escape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default:
        if (u < 0x20 && ch != '\t' && ch != '\n' && ch != '\r')
          o += "\xEF\xBF\xBD";
        else
          o += ch;
    }
  }
  return o;
}

namespace {

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", s);
  return b;
}

// The one-line reason a case is what it is: its first violation, or its message.
std::string headline(const CaseResult& c) {
  std::string h = std::string(to_string(c.status));
  if (c.expected) h += " (baseline: " + std::string(to_string(*c.expected)) + ")";
  if (!c.known_failure.empty()) h += " [" + c.known_failure + "]";
  if (!c.explained_by.empty() && c.explained_by != c.known_failure)
    h += " [explained by known failure " + c.explained_by + "]";
  if (!c.violations.empty()) {
    const ViolationNote& v = c.violations.front();
    h += ": " + std::to_string(c.violation) + " violation(s), first (" + std::to_string(v.x) + "," +
         std::to_string(v.y) + ") " + v.reason + " draw " + std::to_string(v.draw) + ": " + v.bound;
  } else if (!c.message.empty()) {
    h += ": " + c.message;
  }
  return h;
}

std::string details(const CaseResult& c) {
  std::string d = "scene: " + c.path + "\n";
  if (!c.tests.empty()) d += "tests: " + c.tests + "\n";
  if (!c.rule.empty()) d += "rule: " + c.rule + "\n";
  d += "pixels: " + std::to_string(c.exact) + " exact, " + std::to_string(c.permitted) + " permitted, " +
       std::to_string(c.violation) + " violation\n";
  for (const ViolationNote& v : c.violations)
    d += "(" + std::to_string(v.x) + "," + std::to_string(v.y) + ") " + v.reason + " draw " + std::to_string(v.draw) +
         " primitive " + std::to_string(v.primitive) + ": " + v.bound + "\n";
  if (!c.message.empty()) d += c.message + "\n";
  if (!c.stderr_tail.empty()) d += "stderr:\n" + c.stderr_tail + "\n";
  return d;
}

}  // namespace

void write_junit(const RunResults& r, std::ostream& out) {
  const auto n = r.counts();
  const auto at = [&](Status s) { return n[static_cast<std::size_t>(s)]; };
  const std::size_t failures = at(Status::fail) + at(Status::unexpected_pass);
  const std::size_t errors = at(Status::crash) + at(Status::timeout);
  const std::size_t skipped = at(Status::skip) + at(Status::expected_fail);
  std::string suite_name = "rasterproof gate " + r.suite + " on " + r.target;
  if (r.shard_count > 1)
    suite_name += " (shard " + std::to_string(r.shard_index) + "/" + std::to_string(r.shard_count) + ")";
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites tests=\"" << r.cases.size() << "\" failures=\"" << failures << "\" errors=\"" << errors
      << "\" skipped=\"" << skipped << "\" time=\"" << seconds(r.wall_seconds) << "\">\n";
  out << " <testsuite name=\"" << xml_escape(suite_name) << "\" tests=\"" << r.cases.size() << "\" failures=\""
      << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped << "\" time=\"" << seconds(r.wall_seconds)
      << "\">\n";
  for (const CaseResult& c : r.cases) {
    const auto slash = c.name.rfind('/');
    std::string cls = slash == std::string::npos ? std::string("suite") : c.name.substr(0, slash);
    for (char& ch : cls) ch = ch == '/' ? '.' : ch;
    const std::string name = slash == std::string::npos ? c.name : c.name.substr(slash + 1);
    out << "  <testcase classname=\"" << xml_escape(cls) << "\" name=\"" << xml_escape(name) << "\" time=\""
        << seconds(c.seconds) << "\"";
    const std::string head = xml_escape(headline(c));
    const std::string body = xml_escape(details(c));
    switch (c.status) {
      case Status::pass: out << "/>\n"; continue;
      case Status::flake:
        out << ">\n   <system-out>" << head << "\n" << body << "</system-out>\n  </testcase>\n";
        continue;
      case Status::fail:
      case Status::unexpected_pass:
        out << ">\n   <failure type=\"" << to_string(c.status) << "\" message=\"" << head << "\">" << body
            << "</failure>\n  </testcase>\n";
        continue;
      case Status::crash:
      case Status::timeout:
        out << ">\n   <error type=\"" << to_string(c.status) << "\" message=\"" << head << "\">" << body
            << "</error>\n  </testcase>\n";
        continue;
      case Status::skip:
      case Status::expected_fail:
      case Status::count_: out << ">\n   <skipped message=\"" << head << "\"/>\n  </testcase>\n"; continue;
    }
  }
  out << " </testsuite>\n</testsuites>\n";
}

}  // namespace rasterproof::reports
