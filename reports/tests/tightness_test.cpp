// The envelope's tightness in the results model (reports/results.hpp Tightness): a case's JSON
// carries it and reads back, a run's JSON sums it per family, the text summary's line and the
// HTML index's figure show it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "reports/html.hpp"
#include "reports/results.hpp"
#include "reports/summary.hpp"

namespace rasterproof::reports {
namespace {

CaseResult judged(const std::string& name, const std::string& family, std::uint64_t covered, std::uint64_t tight) {
  CaseResult c;
  c.name = name;
  c.attempts = 1;
  c.family = family;
  c.covered = covered;
  c.tight = tight;
  return c;
}

RunResults three_cases() {
  RunResults r;
  r.suite = "s";
  r.cases = {judged("a", "unlit", 100, 90), judged("b", "textured", 50, 10), judged("c", "unlit", 300, 300)};
  CaseResult crashed;
  crashed.name = "d";
  crashed.status = Status::crash;  // not judged: no family, not counted
  r.cases.push_back(crashed);
  return r;
}

TEST(ReportTightness, CaseJsonCarriesAndReadsBack) {
  const CaseResult c = judged("a", "lit", 812, 756);
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j["envelope"]["family"], "lit");
  EXPECT_EQ(j["envelope"]["covered_pixels"], 812);
  EXPECT_EQ(j["envelope"]["tight_pixels"], 756);
  const CaseResult back = case_from_json(j);
  EXPECT_EQ(back.family, "lit");
  EXPECT_EQ(back.covered, 812u);
  EXPECT_EQ(back.tight, 756u);
  CaseResult none;
  none.name = "x";
  EXPECT_FALSE(to_json(none).contains("envelope"));
}

TEST(ReportTightness, RunJsonSumsPerFamily) {
  const nlohmann::json e = to_json(three_cases())["envelope"];
  EXPECT_EQ(e["covered_pixels"], 450);
  EXPECT_EQ(e["tight_pixels"], 400);
  EXPECT_DOUBLE_EQ(e["tight_share"].get<double>(), 400.0 / 450);
  EXPECT_EQ(e["by_family"]["unlit"]["covered_pixels"], 400);
  EXPECT_EQ(e["by_family"]["unlit"]["tight_pixels"], 390);
  EXPECT_DOUBLE_EQ(e["by_family"]["textured"]["tight_share"].get<double>(), 0.2);
  EXPECT_FALSE(e["by_family"].contains("lit"));
  EXPECT_EQ(e["by_family"].size(), 2u);
  Tightness t;
  t.add("lit", 0, 0);
  EXPECT_TRUE(t.to_json()["tight_share"].is_null());
  EXPECT_EQ(run_from_json(to_json(three_cases())).cases[1].tight, 10u);
}

TEST(ReportTightness, SummaryLine) {
  EXPECT_EQ(tightness_line(812, 756), "93.1% of 812 covered pixels within 1 LSB of the format's quantisation");
  EXPECT_EQ(tightness_line(0, 0), "no covered pixels");
  std::ostringstream out;
  print_summary(three_cases(), out);
  EXPECT_NE(out.str().find("== envelope: 88.9% of 450 covered pixels"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("  textured: 20.0% of 50 covered pixels"), std::string::npos) << out.str();
}

TEST(ReportTightness, IndexHasTheFigure) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "rp-tightness-report";
  std::filesystem::remove_all(dir);
  write_run_report(three_cases(), dir, {});
  std::ifstream in(dir / "index.html");
  const std::string h((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(h.find("<h2>Envelope tightness</h2>"), std::string::npos);
  EXPECT_NE(h.find("data-family=\"all\" data-covered=\"450\" data-tight-share=\"0.8889\""), std::string::npos);
  EXPECT_NE(h.find("data-family=\"textured\" data-covered=\"50\" data-tight-share=\"0.2000\""), std::string::npos);
  EXPECT_NE(h.find("<rect class=\"bar-tight\" width=\"40\""), std::string::npos);  // 20% of 200 px
  EXPECT_EQ(h.find(" style="), std::string::npos);  // the page's policy forbids inline style
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rasterproof::reports
