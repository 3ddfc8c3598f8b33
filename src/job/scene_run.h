#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dem/engine.h"
#include "job/run_control.h"
#include "job/scene_job.h"

namespace job {

// Where a scene run's records go. Implementations write files (CsvSceneOutput) or keep them in
// memory (tests).
class SceneSink {
 public:
  virtual ~SceneSink() = default;
  virtual void trajectory(double time, std::uint32_t id, const dem::Particles& particles,
                          std::size_t index) = 0;
  virtual void energy(double time, const dem::EnergyBudget& budget) = 0;
  virtual void final_state(const dem::Particles& particles) = 0;
};

struct SceneRunSummary {
  std::uint64_t steps = 0;
  double time_step = 0.0;     // [s]
  double wall_seconds = 0.0;  // [s] of the stepping itself
  std::size_t particles = 0;
  std::vector<std::string> warnings;
  dem::EnergyBudget final_energy;
};

// The engine of a scene job; errors that only the engine finds (materials out of LIGGGHTS' range,
// too many bead classes, ...) are reported against the file. Throws drumix::Error.
std::unique_ptr<dem::Engine> build_engine(const SceneJob& job);

// The time step of a scene job and the steps its duration takes, as run_scene steps it, without
// building the engine. Errors are reported against the file.
struct SceneJobSteps {
  double time_step = 0.0;  // [s]
  std::uint64_t steps = 0;
};
SceneJobSteps scene_job_steps(const SceneJob& job);

// Builds the scene job's engine, which runs every check the run would (materials, classes,
// contact setup; drumix simulate --dry-run), and returns its warnings. Throws drumix::Error.
std::vector<std::string> check_scene_job(const SceneJob& job);

// Runs the scene for its duration on control.threads threads, recording at the requested
// cadence (at t = 0 and every interval after). A scene neither checkpoints nor resumes: a
// control asking for either is an error. Errors of the scene that only the engine finds are
// reported against the file; a run that goes unstable (non-finite positions) throws
// drumix::Error.
SceneRunSummary run_scene(const SceneJob& job, SceneSink& sink, const RunControl& control = {},
                          const std::function<void(double time)>& progress = {});

}  // namespace job
