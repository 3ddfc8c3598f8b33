#include "study/makespan.h"

#include <algorithm>
#include <functional>

#include "study/core_sharing.h"

namespace study {

double ThreadModel::efficiency(int threads) const {
  const double overhead = 1.0 / std::max(1e-9, two_thread_efficiency) - 1.0;
  return 1.0 / (1.0 + overhead * (std::max(1, threads) - 1));
}

ThreadModel thread_model_for_beads(double beads) {
  // s = 1/e2 - 1 with e2 = speed-up / 2: 1 400 beads at 0.94 gives 1.1277, 29 000 at 1.75 gives
  // 0.1429; then b = (1.1277 - 0.1429) / (1/1400 - 1/29000) and a = 0.1429 - b / 29000.
  constexpr double kSmall = 1400.0;
  constexpr double kLarge = 29000.0;
  constexpr double kSmallOverhead = 2.0 / 0.94 - 1.0;
  constexpr double kLargeOverhead = 2.0 / 1.75 - 1.0;
  constexpr double b = (kSmallOverhead - kLargeOverhead) / (1.0 / kSmall - 1.0 / kLarge);
  constexpr double a = kLargeOverhead - b / kLarge;
  const double overhead = a + b / std::max(1.0, beads);
  return ThreadModel{1.0 / (1.0 + overhead)};
}

int default_thread_count(double beads, int hardware_threads) {
  const ThreadModel model = thread_model_for_beads(beads);
  const auto speed = [&](int threads) { return threads * model.efficiency(threads); };
  int threads = 1;
  while (threads < hardware_threads && speed(threads + 1) >= 1.1 * speed(threads)) ++threads;
  return threads;
}

Makespan projected_makespan(std::vector<double> job_core_hours, int cores, int nodes,
                            const ThreadModel& model) {
  cores = std::max(1, cores);
  nodes = std::max(1, nodes);
  std::sort(job_core_hours.begin(), job_core_hours.end(), std::greater<>());
  struct Running {
    std::size_t job;  // index into job_core_hours (0: the most costly)
    double left;      // core-hours at one thread still to run
    int node;
    int threads;
  };
  std::vector<Running> running;
  std::vector<int> free(static_cast<std::size_t>(nodes), cores);
  const auto rate = [&model](int threads) { return threads * model.efficiency(threads); };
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
      const int threads = threads_for_starting_job(
          free[node], std::min<std::size_t>(waiting, static_cast<std::size_t>(free[node])));
      running.push_back({next, job_core_hours[next], static_cast<int>(node), threads});
      free[node] -= threads;
      ++next;
    }
    // No job waits: each node's cores go to the jobs it runs, as drumix run shares them.
    if (next == job_core_hours.size()) {
      std::vector<std::vector<Running*>> on_node(static_cast<std::size_t>(nodes));
      for (Running& r : running) on_node[static_cast<std::size_t>(r.node)].push_back(&r);
      for (std::size_t node = 0; node < on_node.size(); ++node) {
        auto& jobs = on_node[node];
        if (jobs.empty()) continue;
        std::vector<RunningJob> shares;
        for (const Running* r : jobs) shares.push_back({r->left, r->threads});
        const std::vector<int> threads = shared_threads(cores, shares);
        for (std::size_t k = 0; k < jobs.size(); ++k) jobs[k]->threads = threads[k];
        free[node] = 0;  // (a node runs at most one job per core)
      }
    }
    // On to the next job's end.
    std::size_t first = 0;
    for (std::size_t k = 1; k < running.size(); ++k) {
      if (running[k].left / rate(running[k].threads) <
          running[first].left / rate(running[first].threads)) {
        first = k;
      }
    }
    const double step = running[first].left / rate(running[first].threads);
    if (step > 0.0) {
      for (const Running& r : running) {
        if (r.job == 0)
          result.largest_job_threads = std::max(result.largest_job_threads, r.threads);
      }
    }
    now += step;
    for (Running& r : running) r.left -= step * rate(r.threads);
    running[first].left = 0.0;
    // Every job that ends now (within rounding), together: none gets the others' cores for a
    // step of no length.
    for (auto r = running.begin(); r != running.end();) {
      if (r->left <= 1e-12 * job_core_hours[r->job]) {
        free[static_cast<std::size_t>(r->node)] += r->threads;
        r = running.erase(r);
      } else {
        ++r;
      }
    }
  }
  result.hours = now;
  return result;
}

}  // namespace study
