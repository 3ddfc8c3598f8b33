#include "study/core_sharing.h"

#include <algorithm>
#include <numeric>

namespace study {

int threads_for_starting_job(int free_cores, std::size_t starting) {
  const int jobs = static_cast<int>(std::max<std::size_t>(1, starting));
  return std::max(1, (std::max(0, free_cores) + jobs - 1) / jobs);
}

std::vector<int> shared_threads(int cores, const std::vector<RunningJob>& running) {
  std::vector<int> threads(running.size());
  for (std::size_t k = 0; k < running.size(); ++k) threads[k] = running[k].threads;
  const int count = static_cast<int>(running.size());
  if (count == 0 || count >= cores) return threads;
  std::vector<std::size_t> order(running.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (running[a].work_left != running[b].work_left)
      return running[a].work_left > running[b].work_left;
    return running[a].threads > running[b].threads;
  });
  for (int r = 0; r < count; ++r) {
    threads[order[static_cast<std::size_t>(r)]] = cores / count + (r < cores % count ? 1 : 0);
  }
  return threads;
}

}  // namespace study
