#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

namespace sched::protocol {

// The line protocol a worker (a child process or an MPI rank) speaks to its coordinator, written
// by format() and read by parse() only. One message per line, fields separated by one space,
// numbers as %.17g so that every double crosses bit for bit:
//   S <t> <index> <region> <value>                   one index sample
//   T <t>                                            the samples of time t are complete
//   P <time> <end_time> <particle_steps_per_second>  progress
//   D <particles> <steps> <time_step> <wall_seconds> done
//   E <message>                                      failed (then exit status 3)
//   R <t>                                            (re)started: samples from t on are new
//   W <event> <text>                                 a remark for the job's log, as that event
//   C <seconds>                                      a checkpoint was written, taking that long
// Index and region names are single tokens; texts run to the end of the line (format() turns
// their line breaks and other control characters into spaces).

struct Sample {
  double t = 0.0;
  std::string index;
  std::string region;
  double value = 0.0;
  friend bool operator==(const Sample&, const Sample&) = default;
};
struct SampleTimeDone {
  double t = 0.0;
  friend bool operator==(const SampleTimeDone&, const SampleTimeDone&) = default;
};
struct Progress {
  double time = 0.0;
  double end_time = 0.0;
  double particle_steps_per_second = 0.0;
  friend bool operator==(const Progress&, const Progress&) = default;
};
struct Done {
  std::uint64_t particles = 0;
  std::uint64_t steps = 0;
  double time_step = 0.0;
  double wall_seconds = 0.0;
  friend bool operator==(const Done&, const Done&) = default;
};
struct Failed {
  std::string message;
  friend bool operator==(const Failed&, const Failed&) = default;
};
struct Resumed {
  double t = 0.0;
  friend bool operator==(const Resumed&, const Resumed&) = default;
};
struct Remark {
  std::string event;  // job_events.event: checkpoint_refused, settling_prolonged
  std::string text;
  friend bool operator==(const Remark&, const Remark&) = default;
};
struct Checkpointed {
  double seconds = 0.0;
  friend bool operator==(const Checkpointed&, const Checkpointed&) = default;
};

using Message =
    std::variant<Sample, SampleTimeDone, Progress, Done, Failed, Resumed, Remark, Checkpointed>;

// The message as one line, '\n' included. Throws drumix::Error (internal) for a message the
// protocol cannot carry: a name that is empty or holds white space, a non-finite number.
std::string format(const Message& message);

// One line (without its '\n'). Every field is checked: the tag, the number of fields, numbers
// that are whole and finite (the database keeps no NaN; times and counts non-negative). A malformed
// line throws drumix::Error (internal) quoting it, cut short.
Message parse(std::string_view line);

}  // namespace sched::protocol
