#include "sched/worker.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "core/error.h"
#include "job/drum_job_output.h"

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
      _exit(5);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
}

class StreamingOutput final : public job::DrumJobOutput {
 public:
  StreamingOutput(const study::DrumJob& job, const std::string& folder, int fd)
      : DrumJobOutput(job, folder), fd_(fd) {}

  void samples(double rotation_time, const std::vector<job::Sample>& samples) override {
    DrumJobOutput::samples(rotation_time, samples);
    std::string text;
    for (const auto& s : samples) {
      text += fmt::format("S {:.17g} {} {} {:.17g}\n", s.t, s.index, s.region, s.value);
    }
    write_line(fd_, text);
  }
  void progress(const job::JobProgress& p) override {
    write_line(fd_, fmt::format("P {:.6g} {:.6g} {:.6g}\n", p.time, p.end_time,
                                p.particle_steps_per_second));
  }
  bool stop_requested() override { return g_stop != 0; }

 private:
  int fd_;
};

}  // namespace

void run_worker(const study::StudyJob& job, const std::string& folder, int fd) {
  struct sigaction action {};
  action.sa_handler = on_term;
  sigaction(SIGTERM, &action, nullptr);
  signal(SIGINT, SIG_IGN);  // Ctrl-C reaches the coordinator, which stops us with SIGTERM
  int status = 0;
  try {
    StreamingOutput output(job.job, folder, fd);
    const auto summary = job::run_drum_job(job.job, output);
    output.commit();
    write_line(fd, fmt::format("D {} {} {:.17g} {:.17g}\n", summary.counts[0] + summary.counts[1],
                               summary.steps, summary.time_step, summary.step_seconds));
  } catch (const job::JobStopped&) {
    status = 4;
  } catch (const std::exception& e) {
    std::string message = e.what();
    for (char& c : message) {
      if (c == '\n') c = ' ';
    }
    write_line(fd, "E " + message + "\n");
    status = 3;
  }
  ::close(fd);
  std::fflush(nullptr);
  _exit(status);
}

}  // namespace sched
