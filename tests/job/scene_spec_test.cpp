// Scene files: what a valid one resolves to, and a clear, located error for every malformed one.
#include "job/scene_job.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/error.h"

namespace job {
namespace {

using nlohmann::json;

json base_scene() {
  return json::parse(R"({
    "kind": "scene", "name": "t",
    "materials": {"glass": {"density": 2700, "youngs_modulus": 1e7, "poisson_ratio": 0.22}},
    "species": [{"name": "a", "material": "glass"}, {"name": "b", "material": "glass"}],
    "interactions": {"default": {"restitution": 0.67, "friction": 0.5},
                     "pairs": [{"between": ["a", "b"], "friction": 0.3},
                               {"between": ["b", "wall:glass"], "restitution": 0.9}]},
    "particles": [{"explicit": [{"species": "a", "radius": 0.005, "position": [0, 0, 0.01]},
                                {"species": "b", "radius": 0.0025, "position": [0.02, 0, 0.01]}]},
                  {"lattice": {"species": "b", "radius": 0.0025, "count": 20,
                               "box": {"lower": [0, 0, 0.02], "upper": [0.05, 0.05, 0.05]}}}],
    "walls": [{"name": "floor", "material": "glass", "plane": {"point": [0, 0, 0], "normal": [0, 0, 2]}},
              {"name": "drum", "material": "glass",
               "cylinder": {"origin": [0, 0, 0], "axis": [0, 1, 0], "radius": 0.1, "length": 0.05},
               "rotation": {"axis": [0, 1, 0], "rpm": 30, "start_time": 0.5, "ramp_time": 1}}],
    "duration": 0.01,
    "record": {"trajectories": {"ids": [1], "every": 0.001}}
  })");
}

std::filesystem::path scratch() {
  const auto dir =
      std::filesystem::temp_directory_path() / ("drumix-scene-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string write(const std::string& name, const std::string& text) {
  const auto path = (scratch() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(SceneSpec, ResolvesEveryPart) {
  const SceneJob job = load_scene_job(write("ok.json", base_scene().dump()));
  EXPECT_EQ(job.name, "t");
  EXPECT_EQ(job.scene.particles.size(), 22u);
  EXPECT_EQ(job.scene.species.size(), 2u);
  ASSERT_EQ(job.scene.walls.size(), 2u);
  const auto& plane = std::get<geometry::Plane>(job.scene.walls[0].elements[0]);
  EXPECT_DOUBLE_EQ(plane.normal.z(), 1.0);  // normalised
  EXPECT_NEAR(job.scene.walls[1].motion.spin.omega, 30 * 2 * std::numbers::pi / 60, 1e-12);
  EXPECT_EQ(job.scene.walls[1].motion.spin.start_time, 0.5);
  EXPECT_EQ(job.scene.particle_pairs[0][1].friction, 0.3);
  EXPECT_EQ(job.scene.particle_pairs[1][0].friction, 0.3);
  EXPECT_EQ(job.scene.particle_pairs[0][0].friction, 0.5);
  EXPECT_EQ(job.scene.wall_pairs[1][0].restitution, 0.9);
  EXPECT_EQ(job.scene.wall_pairs[0][0].restitution, 0.67);
  EXPECT_EQ(job.scene.rayleigh_fraction, 0.2);
  EXPECT_EQ(job.scene.contact.models.cohesion, contact::CohesionModel::kOff);  // the default
  EXPECT_EQ(job.scene.particle_pairs[0][1].cohesion_energy_density, 0.0);
  EXPECT_EQ(job.recording.trajectory_ids, std::vector<std::uint32_t>{1});
  // The lattice is reproducible from the seed.
  EXPECT_EQ(load_scene_job(write("ok2.json", base_scene().dump())).scene.particles[5].position,
            job.scene.particles[5].position);
}

struct Malformed {
  std::string name;
  std::function<void(json&)> edit;
  std::string pointer;  // expected location after "FILE: "
  std::string message;  // a part of the expected message
};

TEST(SceneSpec, MalformedScenesNameTheJsonPathAndTheProblem) {
  const std::vector<Malformed> cases = {
      {"unknown-key", [](json& j) { j["durration"] = 1; }, "/", "durration"},
      {"missing-duration", [](json& j) { j.erase("duration"); }, "/", "duration"},
      {"wrong-kind", [](json& j) { j["kind"] = "study"; }, "/kind", ""},
      {"negative-radius", [](json& j) { j["particles"][0]["explicit"][0]["radius"] = -1; },
       "/particles/0/explicit/0/radius", ""},
      {"short-vector",
       [](json& j) {
         j["particles"][0]["explicit"][0]["position"] = {0, 0};
       },
       "/particles/0/explicit/0/position", ""},
      {"poisson-too-large", [](json& j) { j["materials"]["glass"]["poisson_ratio"] = 0.7; },
       "/materials/glass/poisson_ratio", ""},
      {"bad-rolling-model",
       [](json& j) {
         j["contact"] = {{"rolling", "sdt"}};
       },
       "/contact/rolling", ""},
      {"restitution-above-one", [](json& j) { j["interactions"]["default"]["restitution"] = 1.5; },
       "/interactions/default/restitution", ""},
      {"unknown-material", [](json& j) { j["species"][1]["material"] = "steel"; },
       "/species/1/material", "unknown material 'steel' (known: glass)"},
      {"duplicate-species", [](json& j) { j["species"][1]["name"] = "a"; }, "/species/1/name",
       "defined twice"},
      {"unknown-species", [](json& j) { j["particles"][0]["explicit"][1]["species"] = "c"; },
       "/particles/0/explicit/1/species", "unknown species 'c' (known: a, b)"},
      {"zero-normal",
       [](json& j) {
         j["walls"][0]["plane"]["normal"] = {0, 0, 0};
       },
       "/walls/0/plane/normal", "must not be zero"},
      {"two-shapes",
       [](json& j) {
         j["walls"][0]["disk"] = {{"center", {0, 0, 0}}, {"normal", {0, 0, 1}}, {"radius", 1}};
       },
       "/walls/0", "exactly one shape"},
      {"no-shape",
       [](json& j) {
         j["walls"][0].erase("plane");
         j["walls"][0]["removal_time"] = 1;
       },
       "/walls/0", "exactly one shape"},
      {"unknown-wall-material", [](json& j) { j["walls"][0]["material"] = "wood"; },
       "/walls/0/material", "unknown material 'wood'"},
      {"zero-rotation-axis",
       [](json& j) {
         j["walls"][1]["rotation"]["axis"] = {0, 0, 0};
       },
       "/walls/1/rotation/axis", "must not be zero"},
      {"pair-with-unknown-wall",
       [](json& j) {
         j["interactions"]["pairs"][1]["between"] = {"b", "wall:steel"};
       },
       "/interactions/pairs/1/between", "no wall is made of 'steel'"},
      {"no-restitution", [](json& j) { j["interactions"]["default"].erase("restitution"); },
       "/interactions", "no restitution for the pair a-a"},
      {"box-inside-out",
       [](json& j) {
         j["particles"][1]["lattice"]["box"]["upper"] = {0, 0.05, 0.05};
       },
       "/particles/1/lattice/box", "lower < upper"},
      {"bead-at-1e308",
       [](json& j) {
         j["particles"][0]["explicit"][0]["position"] = {1e308, 0, 0.01};
       },
       "/particles/0/explicit/0/position", "beyond drumix's limit of 1000 m"},
      {"box-at-1e308",
       [](json& j) {
         j["particles"][1]["lattice"]["box"]["upper"] = {1e308, 0.05, 0.05};
       },
       "/particles/1/lattice/box/upper", "beyond drumix's limit of 1000 m"},
      {"lattice-too-small", [](json& j) { j["particles"][1]["lattice"]["count"] = 100000; },
       "/particles/1/lattice", "lattice sites for 100000 beads"},
      {"trajectory-id", [](json& j) { j["record"]["trajectories"]["ids"] = {99}; },
       "/record/trajectories/ids/0", "no particle 99"},
      {"missing-stl",
       [](json& j) {
         j["walls"][0].erase("plane");
         j["walls"][0]["stl"] = {{"file", "nowhere.stl"}};
       },
       "/walls/0/stl/file", "cannot"},
      {"both-time-steps",
       [](json& j) {
         j["time_step"] = {{"value", 1e-5}, {"rayleigh_fraction", 0.1}};
       },
       "/time_step", "either"},
      {"material-outside-liggghts-range",
       [](json& j) { j["materials"]["glass"]["youngs_modulus"] = 2e11; }, "/materials/glass",
       "Young"},
      {"trajectory-id-beyond-32-bits",
       [](json& j) { j["record"]["trajectories"]["ids"] = {4294967296ull}; },
       "/record/trajectories/ids/0", ""},
      {"lattice-box-in-millimetres",
       [](json& j) {
         j["particles"][1]["lattice"]["box"] = {{"lower", {0, 0, 0}}, {"upper", {300, 300, 300}}};
       },
       "/particles/1/lattice", "is it in metres?"},
      {"unknown-cohesion-model",
       [](json& j) {
         j["contact"] = {{"cohesion", "jkr"}};
       },
       "/contact/cohesion", ""},
      {"negative-cohesion-energy-density",
       [](json& j) { j["interactions"]["default"]["cohesion_energy_density"] = -1e5; },
       "/interactions/default/cohesion_energy_density", ""},
      {"cohesion-energy-density-without-cohesion-model",
       [](json& j) { j["interactions"]["pairs"][0]["cohesion_energy_density"] = 1e5; },
       "/interactions", "cohesion_energy_density for the pair a-b but no cohesion model"},
      {"epsd-without-history",
       [](json& j) {
         j["contact"] = {{"tangential", "no_history"}, {"rolling", "epsd"}};
       },
       "/contact", "history"},
  };
  for (const auto& c : cases) {
    json j = base_scene();
    c.edit(j);
    const std::string path = write(c.name + ".json", j.dump());
    try {
      load_scene_job(path);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const drumix::Error& e) {
      EXPECT_EQ(e.where(), path + ": " + c.pointer) << c.name << ": " << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << c.name << ": " << e.what();
      EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput) << c.name;
    }
  }
  EXPECT_GE(cases.size(), 20u);
}

TEST(SceneSpec, NumberBeyondDoubleIsAnInputError) {
  std::string text = base_scene().dump();
  text.replace(text.find("10000000.0"), 10, "1e400");
  const std::string path = write("huge.json", text);
  try {
    load_scene_job(path);
    FAIL() << "accepted";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), path);
    EXPECT_EQ(e.kind(), drumix::Error::Kind::kInput);
  }
}

TEST(SceneSpec, StlFacesShareOneHistoryPerFlatFace) {
  // A tilted square of two triangles and a triangle of another plane sharing an edge with it:
  // the square's triangles are one flat face (one history), the third is another.
  const std::string stl =
      "solid t\n"
      "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0.03\nvertex 0.1 0.1 0.03\n"
      "endloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0.1 0.1 0.03\nvertex 0 0.1 0\n"
      "endloop\nendfacet\n"
      "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0.1 0\nvertex -0.1 0.05 0.05\n"
      "endloop\nendfacet\nendsolid t\n";
  write("tilted.stl", stl);
  json j = base_scene();
  j["walls"][0].erase("plane");
  j["walls"][0]["stl"] = {{"file", "tilted.stl"}};
  const SceneJob job = load_scene_job(write("stl.json", j.dump()));
  const auto& groups = job.scene.walls[0].history_groups;
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0], groups[1]);
  EXPECT_NE(groups[0], groups[2]);
}

TEST(SceneSpec, SyntaxErrorsGiveLineAndColumn) {
  const std::string path = write("syntax.json", "{\n  \"kind\": \"scene\",\n  \"name\": ,\n}\n");
  try {
    load_scene_job(path);
    FAIL() << "accepted";
  } catch (const drumix::Error& e) {
    EXPECT_EQ(e.where(), path + ":3:11") << e.what();
    EXPECT_NE(e.message().find("invalid JSON"), std::string::npos);
  }
  EXPECT_THROW(load_scene_job((scratch() / "missing.json").string()), drumix::Error);
}

}  // namespace
}  // namespace job
