#include "sched/worker.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include "core/error.h"
#include "job/drum_job_output.h"
#include "sched/job_checkpoint.h"
#include "sched/protocol.h"
#include "sched/thread_grant.h"
#include "sched/worker_exit.h"

namespace sched {

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_term(int) { g_stop = 1; }

// Writes a whole line or dies trying: the coordinator gone means nobody wants the results.
void write_line(int fd, const std::string& line) {
  const char* data = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      _exit(kWorkerLostCoordinator);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
}

class StreamingOutput final : public job::DrumJobOutput {
 public:
  StreamingOutput(const study::StudyJob& job, const std::string& folder,
                  const job::JobResumeState* resume, const JobChannel& channel)
      : DrumJobOutput(job.job, folder, resume),
        study_job_(job),
        folder_(folder),
        write_(channel.write),
        stop_(channel.stop) {}

  void samples(double rotation_time, const std::vector<job::Sample>& samples) override {
    DrumJobOutput::samples(rotation_time, samples);
    std::string text;
    for (const auto& s : samples) {
      text += protocol::format(protocol::Sample{s.t, s.index, s.region, s.value});
    }
    // The end of this sample time's batch: the coordinator writes it in one transaction.
    text += protocol::format(protocol::SampleTimeDone{rotation_time});
    write_(text);
  }
  void progress(const job::JobProgress& p) override {
    write_(protocol::format(protocol::Progress{p.time, p.end_time, p.particle_steps_per_second}));
  }
  bool stop_requested() override { return stop_(); }
  void settling_prolonged(const study::DrumJob& as_run, const std::string& remark) override {
    DrumJobOutput::settling_prolonged(as_run, remark);
    write_(protocol::format(protocol::Remark{"settling_prolonged", remark}));
  }
  void checkpoint(const job::JobResumeState& state) override {
    const auto start = std::chrono::steady_clock::now();
    store::write_checkpoint(folder_, to_checkpoint(study_job_, state));
    write_(protocol::format(protocol::Checkpointed{
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}));
  }

 private:
  const study::StudyJob& study_job_;
  std::string folder_;
  const std::function<void(const std::string&)>& write_;
  const std::function<bool()>& stop_;
};

}  // namespace

int run_job_streaming(const study::StudyJob& job, const std::string& folder,
                      double checkpoint_every, const JobChannel& channel) {
  const auto& write = channel.write;
  try {
    const ResumePoint resume = find_resume_point(job, folder);
    for (const auto& problem : resume.problems)
      write(protocol::format(protocol::Remark{"checkpoint_refused", problem}));
    job::RunControl control;
    control.checkpoint_every = checkpoint_every;
    control.threads = channel.threads ? std::max(1, channel.threads()) : 1;
    if (channel.threads) control.threads_now = [&channel] { return channel.threads(); };
    if (resume.state) control.resume = &*resume.state;
    // Always first: where the samples of this run start (0 for a fresh start).
    write(protocol::format(
        protocol::Resumed{resume.state ? resume.state->resume_sample_time(job.job) : 0.0}));
    StreamingOutput output(job, folder, control.resume, channel);
    const auto summary = job::run_drum_job(job.job, output, control);
    output.commit();
    write(protocol::format(protocol::Done{summary.counts[0] + summary.counts[1], summary.steps,
                                          summary.time_step, summary.step_seconds}));
    return kWorkerDone;
  } catch (const job::JobStopped&) {
    return kWorkerStopped;
  } catch (const std::exception& e) {
    write(protocol::format(protocol::Failed{e.what()}));
    return kWorkerFailed;
  }
}

void fail_worker(int fd, const std::string& message) {
  write_line(fd, protocol::format(protocol::Failed{message}));
  _exit(kWorkerFailed);
}

void run_worker(const study::StudyJob& job, const std::string& folder, int fd, int grant_fd,
                double checkpoint_every, const JobRunner& runner, int threads) {
  struct sigaction action {};
  action.sa_handler = on_term;
  sigaction(SIGTERM, &action, nullptr);
  signal(SIGINT, SIG_IGN);  // Ctrl-C reaches the coordinator, which stops us with SIGTERM
  std::optional<ThreadGrantReceiver> grants;
  if (grant_fd >= 0) grants.emplace(grant_fd, std::max(1, threads));
  JobChannel channel;
  channel.write = [fd](const std::string& line) { write_line(fd, line); };
  channel.stop = [] { return g_stop != 0; };
  channel.threads = [&grants, threads] { return grants ? grants->latest() : std::max(1, threads); };
  int status = 0;
  try {
    status = runner ? runner(job, folder, checkpoint_every, channel)
                    : run_job_streaming(job, folder, checkpoint_every, channel);
  } catch (const std::exception& e) {
    channel.write(protocol::format(protocol::Failed{e.what()}));
    status = kWorkerFailed;
  }
  ::close(fd);
  std::fflush(nullptr);
  _exit(status);
}

}  // namespace sched
