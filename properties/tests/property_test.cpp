// Runs every property against the target under test (RASTERPROOF_TARGET, default reference),
// one GoogleTest a property. RASTERPROOF_PROPERTY_CASES sets the number of cases (default 100).
// A property the Vulkan spec does not require is an observation on targets other than the
// reference: its outcome is printed, never a failure.
#include <gtest/gtest.h>

#include <cstdlib>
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

TEST_P(PropertyTest, Holds) {
  const Property* p = find_property(GetParam());
  ASSERT_NE(p, nullptr);
  std::string why;
  targets::Target* t = target_under_test(&why);
  if (!t) GTEST_SKIP() << "target " << target_spelling() << " unavailable: " << why;
  std::cout << "property " << p->name << " on " << t->name() << " (" << cases() << " cases)\n  rests on: " << p->rule
            << "\n";
  const RunResult r = run_property(*p, *t, cases());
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
