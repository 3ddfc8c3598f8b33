#include "study/job_id.h"

#include <openssl/evp.h>

#include <array>
#include <cmath>
#include <cstdint>

#include "core/error.h"

namespace study {

namespace {

// Every integer of magnitude up to 2^53 is exact in a double, so the conversion below loses
// nothing; larger integral doubles stay floats rather than pretending to a precision they lack.
constexpr double kExactIntegerLimit = 9007199254740992.0;

}  // namespace

nlohmann::json canonical_numbers(const nlohmann::json& spec) {
  switch (spec.type()) {
    case nlohmann::json::value_t::object: {
      nlohmann::json out = nlohmann::json::object();
      for (const auto& [key, value] : spec.items()) out[key] = canonical_numbers(value);
      return out;
    }
    case nlohmann::json::value_t::array: {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& value : spec) out.push_back(canonical_numbers(value));
      return out;
    }
    case nlohmann::json::value_t::number_unsigned: {
      const auto value = spec.get<std::uint64_t>();
      if (value <= static_cast<std::uint64_t>(INT64_MAX)) {
        return nlohmann::json(static_cast<std::int64_t>(value));
      }
      return spec;
    }
    case nlohmann::json::value_t::number_float: {
      const double value = spec.get<double>();
      if (!std::isfinite(value)) {
        throw drumix::Error("job id", "a resolved job spec holds a NaN or infinite number",
                            drumix::Error::Kind::kInternal);
      }
      if (value == std::trunc(value) && std::fabs(value) <= kExactIntegerLimit) {
        return nlohmann::json(static_cast<std::int64_t>(value));
      }
      return spec;
    }
    default:
      return spec;
  }
}

std::string canonical_job_text(const nlohmann::json& resolved_spec,
                               std::string_view model_version) {
  std::string text = "drumix-job-id-v" + std::to_string(kJobIdFormatVersion) + "\n";
  text.append(model_version);
  text.push_back('\n');
  try {
    text += canonical_numbers(resolved_spec).dump();
  } catch (const nlohmann::json::exception& e) {
    // dump() refuses strings that are not UTF-8; the spec came from a JSON file, so it is a bug.
    throw drumix::Error("job id", std::string("cannot write the job spec: ") + e.what(),
                        drumix::Error::Kind::kInternal);
  }
  return text;
}

std::string sha256_hex(std::string_view data) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  if (EVP_Digest(data.data(), data.size(), digest.data(), &length, EVP_sha256(), nullptr) != 1) {
    throw drumix::Error("job id", "OpenSSL could not compute a SHA-256 digest",
                        drumix::Error::Kind::kInternal);
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 0xf]);
  }
  return hex;
}

JobId compute_job_id(const nlohmann::json& resolved_spec, std::string_view model_version) {
  return JobId{sha256_hex(canonical_job_text(resolved_spec, model_version))};
}

}  // namespace study
