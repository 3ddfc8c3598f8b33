// Job ids: the same physics gives the same id however it is spelled, any change gives a new one.
#include "study/job_id.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace study {
namespace {

using nlohmann::json;

TEST(JobId, Sha256MatchesTheStandardTestVectors) {
  // FIPS 180-2, appendix B.1, and the digest of the empty message.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(JobId, FullIdIsSixtyFourHexDigitsAndShortIdItsPrefix) {
  const JobId id = compute_job_id(json{{"rotation", {{"rpm", 8}}}}, "m1");
  ASSERT_EQ(id.full.size(), 64u);
  EXPECT_EQ(id.full.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(id.short_id().size(), kShortJobIdLength);
  EXPECT_EQ(id.full.compare(0, kShortJobIdLength, id.short_id()), 0);
}

TEST(JobId, KeyOrderDoesNotMatter) {
  const json a = json::parse(R"({"drum": "C", "rotation": {"rpm": 8, "duration": 75}})");
  const json b = json::parse(R"({"rotation": {"duration": 75, "rpm": 8}, "drum": "C"})");
  EXPECT_EQ(compute_job_id(a, "m1"), compute_job_id(b, "m1"));
}

TEST(JobId, IntegralFloatHashesLikeTheInteger) {
  const json integer = json::parse(R"({"rpm": 8, "list": [1, 2], "zero": 0})");
  const json floating = json::parse(R"({"rpm": 8.0, "list": [1.0, 2e0], "zero": -0.0})");
  EXPECT_EQ(compute_job_id(integer, "m1"), compute_job_id(floating, "m1"));
  EXPECT_EQ(canonical_numbers(floating).dump(), R"({"list":[1,2],"rpm":8,"zero":0})");
}

TEST(JobId, NonIntegralAndHugeFloatsStayFloats) {
  EXPECT_NE(compute_job_id(json{{"rpm", 8}}, "m1"), compute_job_id(json{{"rpm", 8.5}}, "m1"));
  EXPECT_TRUE(canonical_numbers(json(1e300)).is_number_float());
  EXPECT_TRUE(canonical_numbers(json(0.001)).is_number_float());
  EXPECT_TRUE(canonical_numbers(json(9007199254740992.0)).is_number_integer());
  EXPECT_TRUE(canonical_numbers(json(18014398509481984.0)).is_number_float());
}

TEST(JobId, UnsignedIntegersHashLikeSignedOnes) {
  EXPECT_EQ(compute_job_id(json{{"seed", 7u}}, "m1"), compute_job_id(json{{"seed", 7}}, "m1"));
  const std::uint64_t big = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(canonical_numbers(json(big)).get<std::uint64_t>(), big);
}

TEST(JobId, ModelVersionChangesTheId) {
  const json spec = json{{"rotation", {{"rpm", 8}}}};
  EXPECT_NE(compute_job_id(spec, "model-1"), compute_job_id(spec, "model-2"));
}

TEST(JobId, CanonicalTextNamesFormatAndModelVersion) {
  EXPECT_EQ(canonical_job_text(json{{"b", 1.0}, {"a", "x"}}, "hooke-1"),
            "drumix-job-id-v1\nhooke-1\n{\"a\":\"x\",\"b\":1}");
}

TEST(JobId, NonFiniteNumberIsAnInternalError) {
  const json spec = json{{"rpm", std::nan("")}};
  try {
    compute_job_id(spec, "m1");
    FAIL() << "a NaN was hashed";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInternal);
  }
}

}  // namespace
}  // namespace study
