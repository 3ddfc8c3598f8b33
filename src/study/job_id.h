#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace study {

// Number of hex digits of a job id that users see (`drumix plan`, directory names, logs).
inline constexpr std::size_t kShortJobIdLength = 16;

// Content hash of a fully resolved job: SHA-256 over the job's canonical text. The same physics
// gives the same id, so extending a study reuses finished jobs; any change gives a new one.
struct JobId {
  std::string full;  // 64 lowercase hex digits

  // The first kShortJobIdLength hex digits.
  std::string short_id() const { return full.substr(0, kShortJobIdLength); }

  friend bool operator==(const JobId&, const JobId&) = default;
  friend auto operator<=>(const JobId&, const JobId&) = default;
};

// Version of the canonical text below; part of the hashed text, so bumping it changes every id.
inline constexpr int kJobIdFormatVersion = 1;

// `spec` with its numbers in one spelling: a float with an integral value (8.0, -0.0, 1e3) becomes
// the integer (8, 0, 1000) when it lies within ±2^53, where every integer is exact in a double;
// unsigned integers become signed ones. So "rpm": 8 and "rpm": 8.0 hash alike. Other floats keep
// nlohmann's shortest round-trip spelling, which is a function of the double alone. Throws
// drumix::Error (kInternal) for NaN or infinity, which a resolved spec must not hold.
nlohmann::json canonical_numbers(const nlohmann::json& spec);

// The hashed text: "drumix-job-id-v<kJobIdFormatVersion>\n<model_version>\n<spec>" where <spec> is
// the compact dump of canonical_numbers(resolved_spec); nlohmann::json keeps object keys sorted, so
// the order keys were written in does not matter. `model_version` names the engine's physics
// (contact models, integrator): a change of it makes every job new.
std::string canonical_job_text(const nlohmann::json& resolved_spec, std::string_view model_version);

// SHA-256 of `data` as 64 lowercase hex digits (OpenSSL's EVP interface).
std::string sha256_hex(std::string_view data);

// The id of a resolved job spec: sha256_hex(canonical_job_text(...)).
JobId compute_job_id(const nlohmann::json& resolved_spec, std::string_view model_version);

}  // namespace study
