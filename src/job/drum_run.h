#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/engine.h"
#include "job/bed_sample.h"
#include "job/run_control.h"
#include "study/drum_job.h"

namespace job {

struct JobProgress {
  std::string phase;  // "fill", "settle", "rotate"
  double time = 0.0;  // simulated [s] since the start of filling
  double end_time = 0.0;
  std::uint64_t steps = 0;
  double particle_steps_per_second = 0.0;  // of the stepping so far
};

// Where a job stands, beyond the engine: enough to continue it bit-identically (store/ writes it
// into checkpoint.h5). Step numbers pin every event, so the cursor is a few counters.
struct JobResumeState {
  dem::EngineState engine;
  std::uint64_t next_sample = 0;    // index of the next sample (t = index x sampling.every)
  std::uint64_t next_snapshot = 0;  // likewise for snapshots
  std::uint64_t next_wave = 1;      // next insertion wave
  std::array<std::size_t, 2> placed{0, 0};
  int filler_waves = 0;
  bool checked_rest = false;
  int settle_extensions = 0;  // how often settling was prolonged (settled_longer)
  double rest_energy_at_rotation = 0.0;
  double max_initial_overlap = 0.0;
  double step_seconds = 0.0;  // timings so far (not part of the results)
  double sample_seconds = 0.0;
  double snapshot_seconds = 0.0;
  // The rotation time of the first sample a resumed run produces: samples from here on are
  // replaced.
  double resume_sample_time(const study::DrumJob& job) const {
    return static_cast<double>(next_sample) * job.sampling.every;
  }
};

// Where a running drum job reports. The file writer of `drumix simulate` and the study workers
// implement it; tests keep everything in memory.
class DrumJobSink {
 public:
  virtual ~DrumJobSink() = default;
  // The indices of the bed at `rotation_time` [s] (0 = the end of settling), in time order.
  virtual void samples(double rotation_time, const std::vector<Sample>& samples) = 0;
  // The bed at a snapshot time; `bed` carries positions, velocities, radii, species, ids.
  virtual void snapshot(double rotation_time, const dem::Engine& engine) = 0;
  // Now and then (about once a second of wall time).
  virtual void progress(const JobProgress&) {}
  // Polled between chunks of steps: true stops the job (after a checkpoint, run_drum_job throws
  // JobStopped).
  virtual bool stop_requested() { return false; }
  // The job's state every RunControl::checkpoint_every, when stopped, and at its end.
  virtual void checkpoint(const JobResumeState&) {}
  // The bed was not at rest at the end of settle_time, so it settles on and the drum starts
  // later: `as_run` is the job with the settling time it now runs with (settled_longer), for
  // whatever depends on when rotation starts (the drawn walls' poses); `remark` says why, for the
  // job's log.
  virtual void settling_prolonged(const study::DrumJob& /*as_run*/, const std::string& /*remark*/) {
  }
};

// A bed still moving at the end of protocol.settle_time settles on, a quarter of settle_time at a
// time, up to kMaxSettleExtensions times (four times settle_time in all), before rotation starts;
// a bed that comes to rest in time never sees this. Some paddled beds take longer to come to rest
// than the drum without internals: at full size, configuration A's mono-disperse bed with one of
// the study's seeds still moves at 1.08e-4 J/kg after 1 s of settling, 3.5e-5 J/kg after 1.25 s.
constexpr double kSettleExtensionShare = 0.25;
constexpr int kMaxSettleExtensions = 12;

// `job` with its settling prolonged `extensions` times: settle_time x (1 + extensions / 4).
study::DrumJob settled_longer(const study::DrumJob& job, int extensions);

// What a drum job's engine makes of it before anything runs (drumix simulate --dry-run): the
// contact time the time step must resolve, and the engine's remarks.
struct DrumJobCheck {
  double time_step = 0.0;              // [s]
  double shortest_contact_time = 0.0;  // [s]
  std::vector<std::string> warnings;
};
DrumJobCheck check_drum_job(const study::DrumJob& job);

// Thrown when the sink asked to stop.
struct JobStopped {};

// What the run measured of itself.
struct DrumJobSummary {
  std::array<std::size_t, 2> counts{0, 0};
  std::uint64_t steps = 0;
  double time_step = 0.0;                // [s]
  double contact_time = 0.0;             // shortest contact duration [s]
  double max_initial_overlap = 0.0;      // largest bead-bead or bead-wall overlap at insertion / r
  double rest_energy_at_rotation = 0.0;  // kinetic energy per unit mass when rotation starts [J/kg]
  double settle_time = 0.0;              // [s] settled for: settle_time or longer, prolonged
  double step_seconds = 0.0;             // wall time of the stepping
  double sample_seconds = 0.0;           // of computing the indices
  double snapshot_seconds = 0.0;         // of the sink's snapshots
  std::uint64_t neighbour_builds = 0;
  std::size_t engine_bytes = 0;
  std::vector<std::string> warnings;
  double particle_steps_per_second() const;
};

// Runs the job from the start of filling to the end of rotation: fill with the splitter, remove
// it, settle, check the bed is at rest, rotate, sampling every sampling.every and snapshotting
// every snapshots.every seconds of rotation (both at rotation time 0 too). Throws drumix::Error,
// naming the job's file, when the time step is unstable for the contact stiffness (fewer than 5
// steps per contact), a bead leaves the drum, a position becomes NaN, or the bed is not at rest
// when rotation should start, even after settling longer (kSettleExtensionShare).
DrumJobSummary run_drum_job(const study::DrumJob& job, DrumJobSink& sink,
                            const RunControl& control = {});

}  // namespace job
