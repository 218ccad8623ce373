// JUnit XML of a run: one <testsuite>, one <testcase> a scene (classname: the scene's folder
// with '/' as '.', name: its file stem). Fail and UnexpectedPass are <failure>s, Crash and
// Timeout <error>s, Skip and ExpectedFail <skipped> (the convention of pytest's xfail: an
// expected failure is neither a pass nor a regression), Pass and Flake plain testcases (a Flake
// says so in <system-out>). Every string is XML-escaped.
#pragma once

#include <ostream>
#include <string>
#include <string_view>

#include "reports/results.hpp"

namespace rasterproof::reports {

void write_junit(const RunResults& r, std::ostream& out);
// Text with &, <, >, " and ' escaped, and control characters other than tab, newline and
// carriage return (not allowed in XML 1.0) replaced by U+FFFD.
std::string xml_escape(std::string_view s);

}  // namespace rasterproof::reports
