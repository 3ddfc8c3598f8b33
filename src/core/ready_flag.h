#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

namespace drumix {

// One thread's word that a stage of its work is done, for threads that wait on it alone rather
// than on the whole team (a barrier would also wait for the threads that need nothing from it).
// The stage is named by a generation that grows with each use, so the flag never needs resetting.
// Writes made before set() are visible to a thread once its wait_for() returns.
// On its own cache line: the owner's neighbours in an array do not slow its writes.
struct alignas(64) ReadyFlag {
  std::atomic<std::uint64_t> generation{0};

  void set(std::uint64_t g) { generation.store(g, std::memory_order_release); }

  // Spins briefly (the wait is usually short, and the owner is running), then yields its core,
  // which the owner may need when there are more threads than cores.
  void wait_for(std::uint64_t g) const {
    for (int spins = 0; generation.load(std::memory_order_acquire) != g; ++spins) {
      if (spins < 4096) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
      } else {
        std::this_thread::yield();
      }
    }
  }
};

}  // namespace drumix
