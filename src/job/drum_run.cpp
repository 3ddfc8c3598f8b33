#include "job/drum_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "job/bed_overlap.h"
#include "job/drum_scene.h"

namespace job {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Steps between the polls of the sink and the checks of the bed: cheap against the steps.
constexpr std::uint64_t kChunkSteps = 500;

// Fewer steps per contact than this is unstable for the contact stiffness: the integrator then
// gains energy in every collision (its stability limit is about 1.6 steps per half period).
constexpr double kMinStepsPerContact = 5.0;

// Fails when a bead is outside the drum by more than its radius (it went through a wall).
void check_contained(const study::DrumJob& job, const dem::Engine& engine) {
  const auto& p = engine.particles();
  const double R = job.drum.radius();
  const double W = job.drum.width;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& x = p.position[i];
    const double r = p.radius[i];
    if (std::hypot(x.x(), x.z()) > R + r || x.y() < -r || x.y() > W + r) {
      throw drumix::Error(job.file, "bead " + std::to_string(p.id[i]) +
                                        " left the drum at t = " + std::to_string(engine.time()) +
                                        " s: the time step is too large or a wall is too thin");
    }
  }
}

double kinetic_energy_per_mass(const dem::Engine& engine) {
  const auto& p = engine.particles();
  double mass = 0.0;
  for (double m : p.mass) mass += m;
  const auto e = engine.energy();
  return mass > 0.0 ? (e.translational + e.rotational) / mass : 0.0;
}

}  // namespace

study::DrumJob settled_longer(const study::DrumJob& job, int extensions) {
  study::DrumJob longer = job;
  longer.protocol.settle_time =
      job.protocol.settle_time * (1.0 + kSettleExtensionShare * extensions);
  return longer;
}

double DrumJobSummary::particle_steps_per_second() const {
  return step_seconds > 0.0 ? static_cast<double>(counts[0] + counts[1]) *
                                  static_cast<double>(steps) / step_seconds
                            : 0.0;
}

DrumJobCheck check_drum_job(const study::DrumJob& job) {
  const auto engine = dem::make_engine(build_drum_scene(job));
  return {engine->time_step(), engine->shortest_contact_time(), engine->warnings()};
}

DrumJobSummary run_drum_job(const study::DrumJob& job, DrumJobSink& sink,
                            const RunControl& control) {
  DrumJobSummary summary;
  summary.counts = job.bed.counts;
  const JobResumeState* resume = control.resume;
  // The job as it runs: with its settling prolonged when the bed was not yet at rest.
  int settle_extensions = resume ? resume->settle_extensions : 0;
  study::DrumJob as_run = settled_longer(job, settle_extensions);
  DrumSetup setup = prepare_drum(as_run);
  const dem::Scene& scene = setup.scene;
  std::unique_ptr<dem::Engine> engine;
  try {
    engine = resume ? dem::restore_engine(scene, resume->engine) : dem::make_engine(scene);
    engine->set_threads(control.threads);
  } catch (const drumix::Error& e) {
    throw drumix::Error(job.file, e.message());
  }
  summary.time_step = engine->time_step();
  summary.contact_time = engine->shortest_contact_time();
  if (summary.time_step * kMinStepsPerContact > summary.contact_time) {
    throw drumix::Error(job.file, "time step " + std::to_string(summary.time_step) +
                                      " s is unstable for the contact stiffness: the shortest "
                                      "contact lasts " +
                                      std::to_string(summary.contact_time) + " s (" +
                                      std::to_string(summary.contact_time / summary.time_step) +
                                      " steps; at least 5 needed)");
  }
  summary.warnings = engine->warnings();
  summary.max_initial_overlap = resume ? resume->max_initial_overlap : largest_overlap(*engine);

  const BedSampler sampler(as_run);
  const double dt = engine->time_step();
  // Every event is pinned to a step number, so the series does not depend on how the stepping is
  // split into chunks.
  const auto step_at = [dt](double t) { return static_cast<std::uint64_t>(std::llround(t / dt)); };
  std::uint64_t rotation_step = step_at(as_run.rotation_start());
  // The end pinned like every sample (rotation start + whole steps of rotation), so the last sample
  // at t = duration always falls inside the run.
  std::uint64_t end_step = rotation_step + step_at(job.rotation.duration);
  const std::uint64_t sample_count = job.sample_times() - 1;  // the index of the last one
  const auto snapshot_count = job.snapshots.every > 0.0
                                  ? static_cast<std::uint64_t>(std::floor(
                                        job.rotation.duration / job.snapshots.every + 1e-9))
                                  : 0;
  std::uint64_t next_sample = 0;
  std::uint64_t next_snapshot = job.snapshots.every > 0.0 ? 0 : 1;
  const auto sample_step = [&](std::uint64_t k) {
    return rotation_step + step_at(k * job.sampling.every);
  };
  const auto snapshot_step = [&](std::uint64_t k) {
    return rotation_step + step_at(k * job.snapshots.every);
  };

  // Insertion waves after the first, each pinned to a step.
  std::size_t next_wave = 1;
  BedFiller& filler = *setup.filler;
  const std::vector<double>& wave_fractions = filler.wave_fractions();
  const std::size_t wave_count = wave_fractions.size();
  const auto wave_step = [&](std::size_t k) {
    return step_at(wave_fractions[k] * job.protocol.fill_time);
  };

  // The bed is checked for rest one step before the drum starts: that step's forces are still
  // those of a drum at rest, so when settling is prolonged from there the run goes on exactly as
  // the job asking for the longer settling time from the start would.
  const auto rest_check_step = [&] { return rotation_step > 0 ? rotation_step - 1 : 0; };
  bool checked_rest = false;
  // Checkpoints at multiples of a whole number of steps.
  const std::uint64_t checkpoint_steps =
      control.checkpoint_every > 0.0 ? std::max<std::uint64_t>(1, step_at(control.checkpoint_every))
                                     : 0;
  std::uint64_t next_checkpoint = 1;
  if (resume) {
    next_sample = resume->next_sample;
    next_snapshot = resume->next_snapshot;
    next_wave = resume->next_wave;
    filler.restore(resume->placed, resume->filler_waves);
    checked_rest = resume->checked_rest;
    summary.rest_energy_at_rotation = resume->rest_energy_at_rotation;
    summary.step_seconds = resume->step_seconds;
    summary.sample_seconds = resume->sample_seconds;
    summary.snapshot_seconds = resume->snapshot_seconds;
    if (checkpoint_steps > 0) next_checkpoint = engine->step_count() / checkpoint_steps + 1;
  }
  const auto state = [&] {
    JobResumeState s;
    s.engine = engine->state();
    s.next_sample = next_sample;
    s.next_snapshot = next_snapshot;
    s.next_wave = next_wave;
    s.placed = filler.placed();
    s.filler_waves = filler.waves();
    s.checked_rest = checked_rest;
    s.settle_extensions = settle_extensions;
    s.rest_energy_at_rotation = summary.rest_energy_at_rotation;
    s.max_initial_overlap = summary.max_initial_overlap;
    s.step_seconds = summary.step_seconds;
    s.sample_seconds = summary.sample_seconds;
    s.snapshot_seconds = summary.snapshot_seconds;
    return s;
  };

  Clock::time_point last_progress = Clock::now();
  while (true) {
    const std::uint64_t now = engine->step_count();
    // A job checkpointed by a drumix whose filler had fewer waves resumes past the waves it
    // never had (its bed was complete): those lie behind it and are skipped, never waited for.
    while (next_wave < wave_count && wave_step(next_wave) < now) ++next_wave;
    if (next_wave < wave_count && now == wave_step(next_wave)) {
      if (!filler.complete()) {
        try {
          engine->add_particles(filler.next_wave(&engine->particles()));
        } catch (const drumix::Error& e) {
          throw drumix::Error(job.file, e.message());
        }
      }
      ++next_wave;
    }
    if (next_wave == wave_count && !filler.complete()) {
      throw drumix::Error(job.file + ": /bed",
                          "the drum could not take the whole bed in " + std::to_string(wave_count) +
                              " insertion waves (placed " + std::to_string(filler.placed()[0]) +
                              " + " + std::to_string(filler.placed()[1]) + " of " +
                              std::to_string(job.bed.counts[0]) + " + " +
                              std::to_string(job.bed.counts[1]) +
                              " beads) before rotation: lower the fill, or use beads smaller "
                              "against the drum");
    }
    if (now >= rest_check_step() && !checked_rest) {
      summary.rest_energy_at_rotation = kinetic_energy_per_mass(*engine);
      if (summary.rest_energy_at_rotation > job.protocol.rest_energy) {
        if (settle_extensions == kMaxSettleExtensions) {
          throw drumix::Error(
              job.file + ": /protocol/settle_time",
              fmt::format("the bed is not at rest when rotation should start, even after {:g} s "
                          "of settling (settle_time {:g} s, prolonged {} times by a quarter): "
                          "kinetic energy {:.3g} J/kg > rest_energy {:.3g} J/kg; settle longer",
                          as_run.protocol.settle_time, job.protocol.settle_time,
                          kMaxSettleExtensions, summary.rest_energy_at_rotation,
                          job.protocol.rest_energy));
        }
        // Settle on: the drum starts a quarter of settle_time later. The engine goes on from its
        // state exactly (as on resume) in the scene whose drum starts turning then.
        as_run = settled_longer(job, ++settle_extensions);
        try {
          const int threads = engine->threads();
          engine = dem::restore_engine(prepare_drum(as_run).scene, engine->state());
          engine->set_threads(threads);
        } catch (const drumix::Error& e) {
          throw drumix::Error(job.file, e.message());
        }
        const std::uint64_t later = step_at(as_run.rotation_start());
        end_step += later - rotation_step;
        rotation_step = later;
        sink.settling_prolonged(
            as_run, fmt::format("not at rest after {:g} s of settling ({:.3g} J/kg > rest_energy "
                                "{:.3g} J/kg): settling on to {:g} s",
                                settled_longer(job, settle_extensions - 1).protocol.settle_time,
                                summary.rest_energy_at_rotation, job.protocol.rest_energy,
                                as_run.protocol.settle_time));
        continue;
      }
      checked_rest = true;
      // A bed can be still and yet hold beads pressed deep into each other, wedged between
      // paddles; rotation would start by releasing that stored energy, which no poured bed has.
      const double overlap = largest_overlap(*engine);
      if (overlap > job.protocol.rest_overlap) {
        throw drumix::Error(job.file + ": /protocol/rest_overlap",
                            "the bed holds locked-in compression when rotation should start: two "
                            "beads overlap by " +
                                std::to_string(overlap) + " of the smaller one's radius > " +
                                "rest_overlap " + std::to_string(job.protocol.rest_overlap));
      }
    }
    if (next_sample <= sample_count && now == sample_step(next_sample)) {
      check_contained(job, *engine);
      const auto t0 = Clock::now();
      sink.samples(next_sample * job.sampling.every,
                   sampler.sample(next_sample * job.sampling.every, *engine));
      summary.sample_seconds += seconds_since(t0);
      ++next_sample;
    }
    if (next_snapshot <= snapshot_count && now == snapshot_step(next_snapshot)) {
      const auto t0 = Clock::now();
      sink.snapshot(next_snapshot * job.snapshots.every, *engine);
      summary.snapshot_seconds += seconds_since(t0);
      ++next_snapshot;
    }
    if (checkpoint_steps > 0 && now == next_checkpoint * checkpoint_steps) {
      sink.checkpoint(state());
      ++next_checkpoint;
    }
    if (now >= end_step) break;

    std::uint64_t target = std::min(end_step, now + kChunkSteps);
    if (now < rotation_step) target = std::min(target, rotation_step);
    if (!checked_rest && now < rest_check_step()) target = std::min(target, rest_check_step());
    if (next_wave < wave_count) target = std::min(target, wave_step(next_wave));
    if (next_sample <= sample_count) target = std::min(target, sample_step(next_sample));
    if (next_snapshot <= snapshot_count) target = std::min(target, snapshot_step(next_snapshot));
    if (checkpoint_steps > 0) target = std::min(target, next_checkpoint * checkpoint_steps);
    const auto t0 = Clock::now();
    try {
      engine->run(target - now);
    } catch (const drumix::Error& e) {
      throw drumix::Error(job.file, e.message());
    }
    summary.step_seconds += seconds_since(t0);
    summary.steps = engine->step_count();
    if (control.threads_now) {
      const int threads = std::max(1, control.threads_now());
      if (threads != engine->threads()) engine->set_threads(threads);
    }
    if (sink.stop_requested()) {
      // The state before this step's events: a resumed run handles them first.
      sink.checkpoint(state());
      throw JobStopped{};
    }
    if (seconds_since(last_progress) >= 1.0) {
      last_progress = Clock::now();
      check_contained(job, *engine);
      JobProgress progress;
      const double t = engine->time();
      progress.phase = t < job.protocol.fill_time    ? "fill"
                       : t < as_run.rotation_start() ? "settle"
                                                     : "rotate";
      progress.time = t;
      progress.end_time = as_run.end_time();
      progress.steps = engine->step_count();
      progress.particle_steps_per_second = summary.particle_steps_per_second();
      sink.progress(progress);
    }
  }
  check_contained(job, *engine);
  sink.checkpoint(state());
  summary.settle_time = as_run.protocol.settle_time;
  summary.steps = engine->step_count();
  summary.neighbour_builds = engine->neighbour_builds();
  summary.engine_bytes = engine->memory_bytes();
  return summary;
}

}  // namespace job
