#include <gtest/gtest.h>
TEST(ExecTarget, Placeholder) {}
