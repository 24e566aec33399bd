// core/error.h: Status and Result<T>, the one error type returned by every module, and the
// in-code origin of a ConfigError.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/config.h"
#include "core/error.h"

namespace {

using ofn::core::failure;
using ofn::core::Result;
using ofn::core::Status;

Result<int> half(int n) {
  if (n % 2 != 0) return failure("odd number " + std::to_string(n));
  return n / 2;
}

Status check_positive(int n) {
  if (n <= 0) return failure("expected a positive number");
  return {};
}

TEST(Error, StatusIsOkByDefaultAndCarriesWhatFailed) {
  const Status ok;
  EXPECT_TRUE(ok.ok);
  EXPECT_TRUE(static_cast<bool>(ok));
  EXPECT_TRUE(ok.what.empty());
  EXPECT_TRUE(Status::good().ok);
  const Status bad = check_positive(-1);
  EXPECT_FALSE(bad.ok);
  EXPECT_FALSE(static_cast<bool>(bad));
  EXPECT_EQ(bad.what, "expected a positive number");
  EXPECT_EQ(Status(failure("x")).what, "x");
  EXPECT_FALSE(Status(failure("x")).ok);
}

TEST(Error, ResultHoldsAValueOrWhatFailed) {
  const Result<int> four = half(8);
  ASSERT_TRUE(four.ok());
  EXPECT_EQ(*four, 4);
  EXPECT_EQ(four.value(), 4);
  EXPECT_TRUE(four.error().empty());
  EXPECT_TRUE(four.status().ok);
  const Result<int> odd = half(3);
  EXPECT_FALSE(odd.ok());
  EXPECT_FALSE(static_cast<bool>(odd));
  EXPECT_EQ(odd.error(), "odd number 3");
  EXPECT_FALSE(odd.status().ok);
  EXPECT_EQ(odd.status().what, "odd number 3");
}

TEST(Error, ResultMovesMoveOnlyValuesOut) {
  Result<std::unique_ptr<int>> r = std::make_unique<int>(7);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(**r, 7);
  std::unique_ptr<int> p = std::move(r).value();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(*p, 7);
  Result<std::string> s = std::string("text");
  EXPECT_EQ(s->size(), 4u);
  const std::string taken = *std::move(s);
  EXPECT_EQ(taken, "text");
}

TEST(Error, ParametersGivenInCodeNameTheirSetAndKey) {
  const ofn::core::ConfigError e(ofn::core::in_code("HorizonParams"), "spline.order",
                                 "expected an order in [4, 12]");
  EXPECT_STREQ(e.what(), "HorizonParams: key 'spline.order': expected an order in [4, 12]");
  EXPECT_EQ(e.loc().line, 0);
  EXPECT_EQ(e.key(), "spline.order");
}

}  // namespace
