// A launcher that runs nothing: each job it starts plays a script of protocol text and an ending,
// one chunk of text per worker each time the coordinator waits, so that the coordinator's every
// behaviour can be driven and observed without processes, signals between them, or MPI.
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sched/launcher.h"
#include "sched/protocol.h"
#include "sched/worker_exit.h"

namespace sched::fakes {

// What one attempt of a job does.
struct FakeAttempt {
  std::vector<std::string> chunks;  // protocol text, one chunk a turn
  int status = kWorkerDone;         // then it ends with this status...
  std::string ending = "the worker exited with status 0";
  bool stopped_from_outside = false;
  // ... unless it runs on after its chunks until the coordinator stops it (it then ends with
  // kWorkerStopped) or abandons it.
  bool until_stopped = false;
};

class FakeLauncher final : public Launcher {
 public:
  // `script(job, attempt)`: what the job's attempt (1, 2, ...) does.
  using Script = std::function<FakeAttempt(const study::StudyJob& job, int attempt)>;

  // `resizes`: whether running jobs' threads can change (false: as srun steps).
  FakeLauncher(int cores, int slots, Script script, bool resizes = true)
      : cores_(cores), slots_(slots), resizes_(resizes), script_(std::move(script)) {}

  struct Worker {
    const study::StudyJob* job = nullptr;
    int attempt = 1;
    int threads = 1;              // what it runs on now
    std::vector<int> thread_log;  // its start, then every grant
    std::deque<std::string> chunks;
    FakeAttempt attempt_script;
    bool stop_asked = false;
    bool abandoned = false;
    bool ended = false;
  };

  std::vector<CorePool> pools() const override {
    int running = 0;
    for (const auto& [id, w] : workers_) running += w.ended ? 0 : 1;
    return {CorePool{cores_, slots_ - running}};
  }
  bool resizes_running_jobs() const override { return resizes_; }

  WorkerId start(const study::StudyJob& job, std::size_t, int threads) override {
    const WorkerId id = next_id_++;
    Worker& w = workers_[id];
    w.job = &job;
    w.attempt = ++attempts_[job.id()];
    w.threads = threads;
    w.thread_log.push_back(threads);
    w.attempt_script = script_(job, w.attempt);
    w.chunks.assign(w.attempt_script.chunks.begin(), w.attempt_script.chunks.end());
    return id;
  }
  std::string where(WorkerId worker) const override { return "fake " + std::to_string(worker); }
  bool grant(WorkerId worker, int threads) override {
    Worker& w = workers_.at(worker);
    w.threads = threads;
    w.thread_log.push_back(threads);
    return true;
  }
  void stop(WorkerId worker) override { workers_.at(worker).stop_asked = true; }
  void abandon(WorkerId worker) override { workers_.at(worker).abandoned = true; }

  std::vector<LauncherEvent> wait(std::chrono::milliseconds) override {
    if (on_turn_) on_turn_(turn_);
    ++turn_;
    std::vector<LauncherEvent> events;
    for (auto& [id, w] : workers_) {
      if (w.ended) continue;
      if (w.abandoned) {
        events.push_back(
            LauncherEvent::end(id, 128 + 9, "the worker was killed by signal 9", false));
      } else if (!w.chunks.empty()) {
        events.push_back(LauncherEvent::output(id, w.chunks.front()));
        w.chunks.pop_front();
        continue;
      } else if (w.stop_asked) {
        events.push_back(
            LauncherEvent::end(id, kWorkerStopped, "the worker exited with status 4", true));
      } else if (w.attempt_script.until_stopped) {
        continue;
      } else {
        events.push_back(LauncherEvent::end(id, w.attempt_script.status, w.attempt_script.ending,
                                            w.attempt_script.stopped_from_outside));
      }
      w.ended = true;
    }
    return events;
  }
  void finish() override { finished_ = true; }

  // Called at the start of each wait() with its count from 0 (a test raises a signal there).
  void on_turn(std::function<void(int)> hook) { on_turn_ = std::move(hook); }

  // Every worker started, in the order started.
  const std::map<WorkerId, Worker>& workers() const { return workers_; }
  bool finished() const { return finished_; }

 private:
  int cores_;
  int slots_;
  bool resizes_;
  Script script_;
  std::map<WorkerId, Worker> workers_;
  std::map<std::string, int> attempts_;
  WorkerId next_id_ = 1;
  int turn_ = 0;
  std::function<void(int)> on_turn_;
  bool finished_ = false;
};

}  // namespace sched::fakes
