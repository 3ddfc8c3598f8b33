#include "contact/model_names.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace contact {
namespace {

TEST(ModelNames, ParsesKnownNames) {
  EXPECT_EQ(parse_normal_model("hooke"), NormalModel::kHooke);
  EXPECT_EQ(parse_normal_model("hertz"), NormalModel::kHertz);
  EXPECT_EQ(parse_tangential_model("history"), TangentialModel::kHistory);
  EXPECT_EQ(parse_tangential_model("no_history"), TangentialModel::kNoHistory);
  EXPECT_EQ(parse_rolling_model("none"), RollingModel::kNone);
  EXPECT_EQ(parse_rolling_model("cdt"), RollingModel::kCdt);
  EXPECT_EQ(parse_rolling_model("epsd"), RollingModel::kEpsd);
  EXPECT_EQ(parse_rolling_model("epsd2"), RollingModel::kEpsd2);
}

TEST(ModelNames, RoundTrip) {
  for (auto m : {NormalModel::kHooke, NormalModel::kHertz}) {
    EXPECT_EQ(parse_normal_model(to_string(m)), m);
  }
  for (auto m : {TangentialModel::kHistory, TangentialModel::kNoHistory}) {
    EXPECT_EQ(parse_tangential_model(to_string(m)), m);
  }
  for (auto m :
       {RollingModel::kNone, RollingModel::kCdt, RollingModel::kEpsd, RollingModel::kEpsd2}) {
    EXPECT_EQ(parse_rolling_model(to_string(m)), m);
  }
}

TEST(ModelNames, UnknownNameThrowsWithList) {
  EXPECT_THROW(parse_normal_model("Hooke"), drumix::Error);  // names are case-sensitive
  EXPECT_THROW(parse_normal_model("hertz/material"), drumix::Error);
  EXPECT_THROW(parse_tangential_model(""), drumix::Error);
  EXPECT_THROW(parse_rolling_model("epsd3"), drumix::Error);
  try {
    parse_normal_model("hook", "job.json: /contact/normal");
    FAIL() << "no error";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), "job.json: /contact/normal");
    EXPECT_EQ(e.message(), "contact: unknown normal model 'hook' (known: hooke hertz)");
  }
}

TEST(ModelNames, Selection) {
  const ModelSelection s = parse_model_selection("hertz", "history", "epsd2");
  EXPECT_EQ(s.normal, NormalModel::kHertz);
  EXPECT_EQ(s.tangential, TangentialModel::kHistory);
  EXPECT_EQ(s.rolling, RollingModel::kEpsd2);
  EXPECT_NO_THROW(parse_model_selection("hooke", "no_history", "cdt"));
  EXPECT_THROW(parse_model_selection("hooke", "no_history", "epsd"), drumix::Error);
  EXPECT_THROW(parse_model_selection("hooke", "no_history", "epsd2"), drumix::Error);
}

}  // namespace
}  // namespace contact
