#include "job/scene_run.h"

#include <chrono>
#include <cmath>

#include "core/error.h"

namespace job {

namespace {

// Whole steps of `dt` in `duration`.
std::uint64_t steps_in(double duration, double dt) {
  return static_cast<std::uint64_t>(std::llround(duration / dt));
}

// Steps between records: the interval rounded to whole steps, at least one.
std::uint64_t steps_per(double interval, double duration, double dt) {
  const double wanted = interval > 0.0 ? interval : duration / 100.0;
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(wanted / dt)));
}

}  // namespace

std::unique_ptr<dem::Engine> build_engine(const SceneJob& job) {
  try {
    return dem::make_engine(job.scene);
  } catch (const drumix::Error& e) {
    throw drumix::Error(job.file, e.what());
  }
}

SceneJobSteps scene_job_steps(const SceneJob& job) {
  try {
    const double dt = dem::scene_time_step(job.scene);
    return {dt, steps_in(job.duration, dt)};
  } catch (const drumix::Error& e) {
    throw drumix::Error(job.file, e.what());
  }
}

std::vector<std::string> check_scene_job(const SceneJob& job) {
  return build_engine(job)->warnings();
}

SceneRunSummary run_scene(const SceneJob& job, SceneSink& sink, const RunControl& control,
                          const std::function<void(double)>& progress) {
  if (control.resume || control.checkpoint_every > 0.0) {
    throw drumix::Error(job.file, "a scene run neither checkpoints nor resumes");
  }
  const std::unique_ptr<dem::Engine> engine = build_engine(job);
  engine->set_threads(control.threads);
  const double dt = engine->time_step();
  const std::uint64_t total = steps_in(job.duration, dt);
  const auto& rec = job.recording;
  const std::uint64_t trajectory_every = steps_per(rec.trajectory_every, job.duration, dt);
  const std::uint64_t energy_every = steps_per(rec.energy_every, job.duration, dt);

  const auto record = [&](std::uint64_t step) {
    const double t = engine->time();
    if (!rec.trajectory_ids.empty() && step % trajectory_every == 0) {
      for (const auto id : rec.trajectory_ids) {
        sink.trajectory(t, id, engine->particles(), engine->index_of(id));
      }
    }
    if (rec.energy && step % energy_every == 0) sink.energy(t, engine->energy());
  };

  record(0);
  const auto start = std::chrono::steady_clock::now();
  // Advance to the next record in one call, so the loop does no per-step bookkeeping.
  std::uint64_t step = 0;
  while (step < total) {
    std::uint64_t next = total;
    if (!rec.trajectory_ids.empty())
      next = std::min(next, (step / trajectory_every + 1) * trajectory_every);
    if (rec.energy) next = std::min(next, (step / energy_every + 1) * energy_every);
    engine->run(next - step);
    step = next;
    record(step);
    if (progress) progress(engine->time());
  }
  SceneRunSummary summary;
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (rec.final_state) sink.final_state(engine->particles());
  summary.steps = total;
  summary.time_step = dt;
  summary.particles = engine->particles().size();
  summary.warnings = engine->warnings();
  summary.final_energy = engine->energy();
  return summary;
}

}  // namespace job
