#include "study/makespan.h"

#include <algorithm>
#include <functional>
#include <queue>

namespace study {

double ThreadModel::efficiency(int threads) const {
  const double overhead = 1.0 / std::max(1e-9, two_thread_efficiency) - 1.0;
  return 1.0 / (1.0 + overhead * (std::max(1, threads) - 1));
}

Makespan projected_makespan(std::vector<double> job_core_hours, int cores, int nodes,
                            const ThreadModel& model) {
  cores = std::max(1, cores);
  nodes = std::max(1, nodes);
  std::sort(job_core_hours.begin(), job_core_hours.end(), std::greater<>());
  struct Running {
    double end;
    int node;
    int threads;
    bool operator>(const Running& o) const { return end > o.end; }
  };
  std::priority_queue<Running, std::vector<Running>, std::greater<>> running;
  std::vector<int> free(static_cast<std::size_t>(nodes), cores);
  Makespan result;
  double now = 0.0;
  std::size_t next = 0;
  while (next < job_core_hours.size() || !running.empty()) {
    // Start what fits now, each job on the node with the most free cores.
    while (next < job_core_hours.size()) {
      const auto node =
          static_cast<std::size_t>(std::max_element(free.begin(), free.end()) - free.begin());
      if (free[node] == 0) break;
      const std::size_t waiting = job_core_hours.size() - next;
      // The jobs that can start on this node with this one: one per free core at most.
      const int starting =
          static_cast<int>(std::min<std::size_t>(waiting, static_cast<std::size_t>(free[node])));
      const int threads = std::max(1, free[node] / std::max(1, starting));
      const double hours = job_core_hours[next] / (threads * model.efficiency(threads));
      if (next == 0) result.largest_job_threads = threads;
      running.push({now + hours, static_cast<int>(node), threads});
      free[node] -= threads;
      ++next;
    }
    const Running done = running.top();
    running.pop();
    now = done.end;
    free[static_cast<std::size_t>(done.node)] += done.threads;
  }
  result.hours = now;
  return result;
}

}  // namespace study
