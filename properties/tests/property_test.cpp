// Runs every property against the target under test (RASTERPROOF_TARGET, default reference),
// one GoogleTest a property. RASTERPROOF_PROPERTY_CASES sets the number of cases (default 100).
// A property the Vulkan spec does not require is an observation on targets other than the
// reference: its outcome is printed, never a failure.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "properties/harness.hpp"

namespace rasterproof::properties {
namespace {

int cases() {
  const char* c = std::getenv("RASTERPROOF_PROPERTY_CASES");
  const int n = c ? std::atoi(c) : 0;
  return n > 0 ? n : 100;
}

class PropertyTest : public ::testing::TestWithParam<std::string> {};

// A counterexample's file is new for every failure: named by property, target and run, with a
// count should the name exist (an earlier failure of the same run is kept).
TEST(Counterexample, PathsNameTheTargetAndNeverRepeat) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rasterproof-cx-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ::setenv("RASTERPROOF_PROPERTY_OUT", dir.c_str(), 1);
  const std::string a = counterexample_path("blend-laws", "vulkan:llvmpipe (LLVM 15.0.6, 256 bits)");
  EXPECT_EQ(std::filesystem::path(a).parent_path(), dir);
  EXPECT_NE(a.find("blend-laws--vulkan-llvmpipe-LLVM-15.0.6-256-bits--"), std::string::npos) << a;
  std::ofstream(a) << "{}";
  const std::string b = counterexample_path("blend-laws", "vulkan:llvmpipe (LLVM 15.0.6, 256 bits)");
  EXPECT_NE(a, b);
  EXPECT_FALSE(std::filesystem::exists(b));
  EXPECT_NE(counterexample_path("blend-laws", "reference"), b);
  std::filesystem::remove_all(dir);
}

TEST_P(PropertyTest, Holds) {
  const Property* p = find_property(GetParam());
  ASSERT_NE(p, nullptr);
  std::string why;
  targets::Target* t = target_under_test(&why);
  if (!t) GTEST_SKIP() << "target " << target_spelling() << " unavailable: " << why;
  std::cout << "property " << p->name << " on " << t->name() << " (" << cases() << " cases)\n  rests on: " << p->rule
            << "\n";
  const RunResult r = run_property(*p, *t, cases());
  if (r.skipped) GTEST_SKIP() << "property " << p->name << " does not apply to " << t->name() << ": " << r.message;
  const bool observation_only = p->requirement == Requirement::reference_only && t->name() != "reference";
  if (observation_only) {
    std::cout << "  observation (not required by Vulkan): " << (r.passed ? "holds" : "does not hold") << "\n";
    if (!r.passed) std::cout << r.message << "\n";
    return;
  }
  EXPECT_TRUE(r.passed) << r.message;
  if (r.passed) {
    EXPECT_GE(r.cases, cases());
  }
}

std::vector<std::string> names() {
  std::vector<std::string> v;
  for (const Property& p : all_properties()) v.push_back(p.name);
  return v;
}

INSTANTIATE_TEST_SUITE_P(All, PropertyTest, ::testing::ValuesIn(names()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace rasterproof::properties
