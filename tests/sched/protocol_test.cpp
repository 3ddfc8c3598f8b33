// The worker protocol: every message crosses format() and parse() unchanged, doubles bit for
// bit; every malformed line is an error that quotes it.
#include "sched/protocol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"

namespace sched::protocol {
namespace {

using ::testing::HasSubstr;

Message round_trip(const Message& m) {
  const std::string line = format(m);
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1) << "one line: " << line;
  return parse(std::string_view(line).substr(0, line.size() - 1));
}

TEST(Protocol, EveryMessageRoundTrips) {
  const double third = 1.0 / 3.0;
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double huge = std::numeric_limits<double>::max();
  const std::vector<Message> messages = {
      Sample{0.0, "nn", "all", third},
      Sample{74.99999999999999, "lacey_cyl_3x8x4", "near_wall", -tiny},
      Sample{1e-300, "repose_angle", "all", huge},
      SampleTimeDone{0.5},
      Progress{1.25, 77.0, 8.4e6},
      Done{30241, 4'294'967'297ull, 2.2e-6, 3600.125},
      Failed{"the bed does not fit: 12 % short"},
      Resumed{0.0},
      Resumed{35.5},
      Remark{"checkpoint_refused",
             "checkpoint.h5: truncated (read 10 of 20 bytes); used checkpoint.prev.h5"},
      Remark{"settling_prolonged", "not at rest after 1 s of settling: settling on to 1.25 s"},
      Checkpointed{0.0123},
  };
  for (const auto& m : messages) {
    SCOPED_TRACE(format(m));
    EXPECT_EQ(round_trip(m), m);
  }
}

TEST(Protocol, DoublesCrossBitForBit) {
  double x = 0.1;
  for (int k = 0; k < 2000; ++k) {
    x = std::nextafter(x * 1.37 + 1e-7, 1e300);
    const auto back = std::get<Sample>(round_trip(Sample{x, "nn", "all", -x}));
    ASSERT_EQ(std::memcmp(&back.t, &x, sizeof x), 0) << format(Sample{x, "nn", "all", -x});
    const double minus = -x;
    ASSERT_EQ(std::memcmp(&back.value, &minus, sizeof x), 0);
  }
}

TEST(Protocol, TextsBecomeOneLine) {
  const auto failed = std::get<Failed>(round_trip(Failed{"first line\nsecond\tline\r"}));
  EXPECT_EQ(failed.message, "first line second line ");
  EXPECT_EQ(std::get<Remark>(round_trip(Remark{"checkpoint_refused", "a\nb"})).text, "a b");
}

TEST(Protocol, WhatTheProtocolCannotCarryIsRefusedWhenWritten) {
  EXPECT_THROW(format(Sample{0.0, "two words", "all", 1.0}), drumix::Error);
  EXPECT_THROW(format(Sample{0.0, "nn", "", 1.0}), drumix::Error);
  EXPECT_THROW(format(Sample{0.0, "nn", "all", std::nan("")}), drumix::Error);
  EXPECT_THROW(format(SampleTimeDone{std::numeric_limits<double>::infinity()}), drumix::Error);
  EXPECT_THROW(format(Remark{"two words", "text"}), drumix::Error);
}

TEST(Protocol, MalformedLinesAreErrorsQuotingThem) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "empty line"},
      {"X 1 2", "unknown tag"},
      {"S", "no fields"},
      {"S 0.5 nn all", "3 fields, 4 expected"},
      {"S 0.5 nn all 0.1 9", "5 fields, 4 expected"},
      {"S 0.5 nn all notanumber", "field 4 is not a number"},
      {"S 0.5 nn all 0.1x", "field 4 is not a number"},
      {"S 0.5 nn all nan", "field 4 is not finite"},
      {"S -1 nn all 0.1", "field 1 is negative"},
      {"S 0.5  all 0.1", "empty field"},
      {"T", "no fields"},
      {"T inf", "field 1 is not finite"},
      {"T 0.5 0.6", "2 fields, 1 expected"},
      {"P 1 2", "2 fields, 3 expected"},
      {"D 100 2000 1e-6", "3 fields, 4 expected"},
      {"D 1.5 2000 1e-6 10", "field 1 is not a whole number"},
      {"D -3 2000 1e-6 10", "field 1 is not a whole number"},
      {"R", "no fields"},
      {"R x", "field 1 is not a number"},
      {"C 1 2", "2 fields, 1 expected"},
      {"E", "no text"},
      {"W checkpoint_refused", "no event name and text"},
      {"Sx 0.5 nn all 0.1", "no fields after the tag"},
  };
  for (const auto& [line, why] : cases) {
    SCOPED_TRACE(line);
    try {
      parse(line);
      ADD_FAILURE() << "accepted";
    } catch (const drumix::Error& e) {
      EXPECT_EQ(e.kind(), drumix::Error::Kind::kInternal);
      EXPECT_THAT(e.message(), HasSubstr("malformed line '" + line + "'"));
      EXPECT_THAT(e.message(), HasSubstr(why));
    }
  }
}

TEST(Protocol, AHugeLineIsQuotedShort) {
  const std::string line = "S 0.5 nn all " + std::string(100000, '7') + "x";
  try {
    parse(line);
    FAIL();
  } catch (const drumix::Error& e) {
    EXPECT_LT(e.message().size(), 400u);
  }
}

}  // namespace
}  // namespace sched::protocol
