#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bench {

// FNV-1a over raw bytes: the benchmarks' fingerprint of a final state, so that two runs that
// should be bit-identical (thread counts, builds) can be compared by one number.
class FnvHash {
 public:
  void add(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) {
      h_ ^= p[k];
      h_ *= 1099511628211ull;
    }
  }
  template <class T>
  void add_all(const std::vector<T>& values) {
    add(values.data(), values.size() * sizeof(T));
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

}  // namespace bench
