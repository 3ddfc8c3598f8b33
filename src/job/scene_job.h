#pragma once

#include <string>

#include "dem/scene.h"
#include "study/scene_spec.h"

namespace job {

// A scene job (schemas/scene.schema.json) as the engine runs it.
struct SceneJob {
  std::string file;
  std::string name;
  dem::Scene scene;
  double duration = 0.0;  // [s]
  study::SceneRecording recording;
};

// The engine's scene of a scene file's spec: its walls' elements (STL meshes read, relative to the
// scene's folder, triangles of one flat face sharing a contact history) and its particles, the
// lattices filled in the file's order from one generator seeded by the scene's seed. Throws
// drumix::Error as "FILE: /json/pointer: what is wrong" for a mesh that cannot be read or has no
// triangle, and a lattice box too small for its beads.
dem::Scene build_scene(const study::SceneSpec& spec);

// Reads, validates and resolves a scene file (study::load_scene_spec), then builds its scene.
// Throws drumix::Error.
SceneJob load_scene_job(const std::string& path);

}  // namespace job
