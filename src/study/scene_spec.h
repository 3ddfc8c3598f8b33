#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/scene.h"

namespace study {

// What `drumix simulate` records of a scene job.
struct SceneRecording {
  std::vector<std::uint32_t> trajectory_ids;  // particles whose trajectories are written
  double trajectory_every = 0.0;              // [s]; 0: every 1/100 of the duration
  double energy_every = 0.0;                  // [s]; 0: every 1/100 of the duration
  bool energy = true;
  bool final_state = true;
};

// A scene job (schemas/scene.schema.json), resolved into the engine's scene.
struct SceneJob {
  std::string file;
  std::string name;
  dem::Scene scene;
  double duration = 0.0;  // [s]
  SceneRecording recording;
};

// Reads, validates (schema, then meaning: names that exist, non-zero axes, one shape per wall,
// boxes with lower < upper, ...) and resolves a scene file. STL paths are relative to the file.
// Throws drumix::Error as "FILE: /json/pointer: what is wrong".
SceneJob load_scene_job(const std::string& path);

}  // namespace study
