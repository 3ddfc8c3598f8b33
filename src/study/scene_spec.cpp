#include "study/scene_spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>
#include <string_view>
#include <type_traits>

#include "contact/materials.h"
#include "core/error.h"
#include "core/random.h"
#include "dem/insertion.h"
#include "geometry/stl.h"
#include "geometry/triangle_mesh.h"
#include "study/embedded_schemas.h"
#include "study/json_document.h"

namespace study {

namespace {

using drumix::Vec3;
using nlohmann::json;

Vec3 vec3(const json& j) {
  return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

// Reads the document with its path for messages.
class SceneReader {
 public:
  explicit SceneReader(JsonDocument document) : doc_(std::move(document)) {}

  SceneJob read() {
    const json& root = doc_.root;
    SceneJob job;
    job.file = doc_.path;
    job.name = root["name"].get<std::string>();
    job.duration = root["duration"].get<double>();
    dem::Scene& scene = job.scene;
    scene.seed = root.value("seed", 0ull);

    for (const auto& [name, m] : root["materials"].items()) {
      materials_[name] = {m["density"].get<double>(), m["youngs_modulus"].get<double>(),
                          m["poisson_ratio"].get<double>()};
    }
    const json& species = root["species"];
    for (std::size_t s = 0; s < species.size(); ++s) {
      const std::string name = species[s]["name"].get<std::string>();
      const std::string material = species[s]["material"].get<std::string>();
      if (!materials_.count(material)) {
        fail(json_pointer({"species", std::to_string(s), "material"}),
             "unknown material '" + material + "'" + known(materials_));
      }
      if (!species_index_.emplace(name, s).second) {
        fail(json_pointer({"species", std::to_string(s), "name"}),
             "species '" + name + "' is defined twice");
      }
      scene.species.push_back({name, materials_.at(material)});
    }

    read_contact(root.value("contact", json::object()), scene);
    for (const auto& [name, material] : materials_) {
      try {
        contact::check_material(material, scene.contact.material_checks);
      } catch (const drumix::Error& e) {
        fail(json_pointer({"materials", name}), e.message());
      }
    }
    if (root.contains("gravity")) scene.gravity = vec3(root["gravity"]);
    if (root.contains("time_step")) {
      const json& dt = root["time_step"];
      if (dt.contains("value") && dt.contains("rayleigh_fraction")) {
        fail("/time_step", "give either value or rayleigh_fraction, not both");
      }
      scene.time_step = dt.value("value", 0.0);
      scene.rayleigh_fraction = dt.value("rayleigh_fraction", 0.2);
    }
    if (root.contains("neighbour")) {
      scene.neighbours.skin = root["neighbour"].value("skin", scene.neighbours.skin);
      scene.neighbours.reorder = root["neighbour"].value("reorder", true);
    }

    if (root.contains("walls")) read_walls(root["walls"], scene);
    read_interactions(root.value("interactions", json::object()), scene);
    read_particles(root["particles"], scene);
    read_recording(root.value("record", json::object()), job);
    return job;
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    fail_at(doc_, pointer, message);
  }

  template <class Map>
  static std::string known(const Map& map) {
    std::string list;
    for (const auto& [name, value] : map) list += (list.empty() ? "" : ", ") + name;
    return list.empty() ? "" : " (known: " + list + ")";
  }

  Vec3 direction(const json& j, const std::string& pointer) const {
    const Vec3 v = vec3(j);
    if (!(v.norm() > 0.0)) fail(pointer, "the direction must not be zero");
    return v.normalized();
  }

  void read_contact(const json& c, dem::Scene& scene) {
    auto& settings = scene.contact;
    settings.models =
        contact::parse_model_selection(c.value("normal", "hooke"), c.value("tangential", "history"),
                                       c.value("rolling", "none"), doc_.path + ": /contact");
    settings.models.cohesion = contact::parse_cohesion_model(c.value("cohesion", "off"),
                                                             doc_.path + ": /contact/cohesion");
    // Each model's settings by the keys it declares (kParamKeys); absent keys keep the defaults.
    settings.params.for_each_key([&](std::string_view key, auto& value) {
      const std::string name(key);
      if (c.contains(name)) value = c[name].get<std::remove_reference_t<decltype(value)>>();
    });
    settings.material_checks.soft_particles = c.value("soft_particles", false);
    settings.material_checks.hard_particles = c.value("hard_particles", false);
    scene.neighbours.separated_history = c.value("separated_history", "clear") == "clear"
                                             ? dem::SeparatedHistory::kClear
                                             : dem::SeparatedHistory::kKeepUntilRebuild;
  }

  std::size_t wall_material(const std::string& name, const std::string& pointer,
                            dem::Scene& scene) {
    if (!materials_.count(name))
      fail(pointer, "unknown material '" + name + "'" + known(materials_));
    const auto it = wall_material_index_.find(name);
    if (it != wall_material_index_.end()) return it->second;
    scene.wall_materials.push_back(materials_.at(name));
    wall_material_index_[name] = scene.wall_materials.size() - 1;
    return scene.wall_materials.size() - 1;
  }

  void read_walls(const json& walls, dem::Scene& scene) {
    const std::set<std::string> shapes{"plane", "disk", "cylinder", "box", "stl"};
    std::set<std::string> names;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const json& j = walls[w];
      const std::string at = json_pointer({"walls", std::to_string(w)});
      dem::Wall wall;
      wall.name = j["name"].get<std::string>();
      if (!names.insert(wall.name).second) {
        fail(at + "/name", "wall '" + wall.name + "' is defined twice");
      }
      wall.material = wall_material(j["material"].get<std::string>(), at + "/material", scene);
      std::vector<std::string> given;
      for (const auto& s : shapes) {
        if (j.contains(s)) given.push_back(s);
      }
      if (given.size() != 1) {
        fail(at, "a wall needs exactly one shape (plane, disk, cylinder, box or stl), found " +
                     std::to_string(given.size()));
      }
      const std::string shape = given[0];
      const json& s = j[shape];
      const std::string sp = at + "/" + shape;
      if (shape == "plane") {
        wall.elements = {geometry::Plane{vec3(s["point"]), direction(s["normal"], sp + "/normal")}};
      } else if (shape == "disk") {
        wall.elements = {geometry::Disk{vec3(s["center"]), direction(s["normal"], sp + "/normal"),
                                        s["radius"].get<double>()}};
      } else if (shape == "cylinder") {
        wall.elements = {
            geometry::InnerCylinder{vec3(s["origin"]), direction(s["axis"], sp + "/axis"),
                                    s["radius"].get<double>(), 0.0, s["length"].get<double>()}};
      } else if (shape == "box") {
        const Vec3 half = vec3(s["half_extents"]);
        if (!(half.array() > 0.0).all()) fail(sp + "/half_extents", "must be positive");
        const Vec3 deg = s.contains("rotation_deg") ? vec3(s["rotation_deg"]) : Vec3::Zero();
        const Vec3 rad = deg * std::numbers::pi / 180.0;
        const Eigen::Matrix3d axes =
            (Eigen::AngleAxisd(rad.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rad.y(), Vec3::UnitY()) *
             Eigen::AngleAxisd(rad.x(), Vec3::UnitX()))
                .toRotationMatrix();
        wall.elements = {geometry::OrientedBox{vec3(s["center"]), half, axes}};
      } else {
        read_stl_wall(s, sp, wall);
      }
      if (j.contains("rotation")) {
        const json& r = j["rotation"];
        wall.motion.origin = r.contains("origin") ? vec3(r["origin"]) : Vec3::Zero();
        wall.motion.axis = direction(r["axis"], at + "/rotation/axis");
        wall.motion.spin.omega = r["rpm"].get<double>() * 2.0 * std::numbers::pi / 60.0;
        wall.motion.spin.start_time = r.value("start_time", 0.0);
        wall.motion.spin.ramp_time = r.value("ramp_time", 0.0);
      }
      if (j.contains("removal_time")) wall.removal_time = j["removal_time"].get<double>();
      scene.walls.push_back(std::move(wall));
    }
  }

  void read_stl_wall(const json& s, const std::string& pointer, dem::Wall& wall) const {
    std::filesystem::path file = s["file"].get<std::string>();
    if (file.is_relative()) file = std::filesystem::path(doc_.path).parent_path() / file;
    geometry::StlMesh mesh;
    try {
      mesh = geometry::read_stl(file.string(), s.value("scale", 1.0));
    } catch (const drumix::Error& e) {
      fail(pointer + "/file", e.what());
    }
    const auto triangles = geometry::build_mesh(mesh.triangles);
    if (triangles.empty()) fail(pointer + "/file", "the mesh has no triangle of non-zero area");
    // Triangles of one flat face share a contact history, so a bead sliding across a flat
    // triangulated wall keeps its tangential spring (LIGGGHTS copies it between coplanar faces).
    wall.history_groups = geometry::flat_face_groups(triangles);
    wall.elements.assign(triangles.begin(), triangles.end());
  }

  std::uint8_t species_of(const std::string& name, const std::string& pointer) const {
    const auto it = species_index_.find(name);
    if (it == species_index_.end())
      fail(pointer, "unknown species '" + name + "'" + known(species_index_));
    return static_cast<std::uint8_t>(it->second);
  }

  void read_interactions(const json& j, dem::Scene& scene) {
    const std::size_t n = scene.species.size();
    const std::size_t w = scene.wall_materials.size();
    // -1 marks a coefficient nobody gave.
    const contact::PairCoefficients unset{-1.0, -1.0, -1.0, -1.0, -1.0};
    auto merge = [](contact::PairCoefficients base, const json& c) {
      if (c.contains("restitution")) base.restitution = c["restitution"].get<double>();
      if (c.contains("friction")) base.friction = c["friction"].get<double>();
      if (c.contains("rolling_friction"))
        base.rolling_friction = c["rolling_friction"].get<double>();
      if (c.contains("rolling_viscous_damping")) {
        base.rolling_viscous_damping = c["rolling_viscous_damping"].get<double>();
      }
      if (c.contains("cohesion_energy_density")) {
        base.cohesion_energy_density = c["cohesion_energy_density"].get<double>();
      }
      return base;
    };
    const contact::PairCoefficients fallback = merge(unset, j.value("default", json::object()));
    scene.particle_pairs.assign(n, std::vector<contact::PairCoefficients>(n, fallback));
    scene.wall_pairs.assign(n, std::vector<contact::PairCoefficients>(w, fallback));
    const json pairs = j.value("pairs", json::array());
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const std::string at = json_pointer({"interactions", "pairs", std::to_string(p), "between"});
      const std::string a = pairs[p]["between"][0].get<std::string>();
      const std::string b = pairs[p]["between"][1].get<std::string>();
      const bool wall_a = a.rfind("wall:", 0) == 0;
      const bool wall_b = b.rfind("wall:", 0) == 0;
      if (wall_a && wall_b) fail(at, "a pair needs at least one species");
      if (wall_a || wall_b) {
        const std::string material = (wall_a ? a : b).substr(5);
        const std::uint8_t s = species_of(wall_a ? b : a, at);
        const auto it = wall_material_index_.find(material);
        if (it == wall_material_index_.end()) {
          fail(at, "no wall is made of '" + material + "'" + known(wall_material_index_));
        }
        scene.wall_pairs[s][it->second] = merge(scene.wall_pairs[s][it->second], pairs[p]);
      } else {
        const std::uint8_t s = species_of(a, at);
        const std::uint8_t t = species_of(b, at);
        scene.particle_pairs[s][t] = merge(scene.particle_pairs[s][t], pairs[p]);
        scene.particle_pairs[t][s] = scene.particle_pairs[s][t];
      }
    }
    // Restitution has no sensible default; the rest default to 0 (no friction).
    auto finish = [&](contact::PairCoefficients& c, const std::string& what) {
      if (c.restitution < 0.0) {
        fail("/interactions",
             "no restitution for " + what + ": give interactions.default or a pair");
      }
      for (double* v : {&c.friction, &c.rolling_friction, &c.rolling_viscous_damping,
                        &c.cohesion_energy_density}) {
        if (*v < 0.0) *v = 0.0;
      }
      // An energy density with no cohesion model would be silently ignored.
      if (c.cohesion_energy_density > 0.0 &&
          scene.contact.models.cohesion == contact::CohesionModel::kOff) {
        fail("/interactions", "a cohesion_energy_density for " + what +
                                  " but no cohesion model: set contact.cohesion");
      }
    };
    for (std::size_t s = 0; s < n; ++s) {
      for (std::size_t t = 0; t < n; ++t) {
        finish(scene.particle_pairs[s][t],
               "the pair " + scene.species[s].name + "-" + scene.species[t].name);
      }
      for (const auto& [name, index] : wall_material_index_) {
        finish(scene.wall_pairs[s][index], "the pair " + scene.species[s].name + "-wall:" + name);
      }
    }
  }

  // The neighbour grid spans the scene: a bead a kilometre (or 1e308 m) away is a typo that
  // would make it vast (docs/limits.md).
  void check_coordinates(const Vec3& x, const std::string& pointer) const {
    constexpr double kMaxCoordinate = 1000.0;  // [m]
    if (!(x.array().abs() <= kMaxCoordinate).all()) {
      fail(pointer, fmt::format("({:g}, {:g}, {:g}) m lies beyond drumix's limit of {:g} m from "
                                "the origin on some axis (see docs/limits.md)",
                                x.x(), x.y(), x.z(), kMaxCoordinate));
    }
  }

  void read_particles(const json& blocks, dem::Scene& scene) {
    drumix::Random random(scene.seed);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const std::string at = json_pointer({"particles", std::to_string(b)});
      if (blocks[b].contains("explicit")) {
        const json& list = blocks[b]["explicit"];
        for (std::size_t k = 0; k < list.size(); ++k) {
          const json& p = list[k];
          const std::string pk = at + "/explicit/" + std::to_string(k);
          dem::ParticleInit init;
          init.species = species_of(p["species"].get<std::string>(), pk + "/species");
          init.radius = p["radius"].get<double>();
          init.position = vec3(p["position"]);
          check_coordinates(init.position, pk + "/position");
          if (p.contains("velocity")) init.velocity = vec3(p["velocity"]);
          if (p.contains("angular_velocity")) init.angular_velocity = vec3(p["angular_velocity"]);
          scene.particles.push_back(init);
        }
        continue;
      }
      const json& l = blocks[b]["lattice"];
      const std::string pl = at + "/lattice";
      const double radius = l["radius"].get<double>();
      const Vec3 lower = vec3(l["box"]["lower"]);
      const Vec3 upper = vec3(l["box"]["upper"]);
      check_coordinates(lower, pl + "/box/lower");
      check_coordinates(upper, pl + "/box/upper");
      if (!(lower.array() < upper.array()).all()) fail(pl + "/box", "needs lower < upper");
      const auto inside = [&](const Vec3& x) {
        return (x.array() >= (lower.array() + radius)).all() &&
               (x.array() <= (upper.array() - radius)).all();
      };
      std::vector<dem::ParticleInit> beads;
      try {
        beads = dem::lattice_fill(l["count"].get<std::size_t>(), radius,
                                  species_of(l["species"].get<std::string>(), pl + "/species"),
                                  lower, upper, inside, random, l.value("spacing_factor", 1.05),
                                  l.value("jitter", 0.9),
                                  l.contains("velocity") ? vec3(l["velocity"]) : Vec3::Zero());
      } catch (const drumix::Error& e) {
        fail(pl, e.message());
      }
      const double spread = l.value("velocity_spread", 0.0);
      for (auto& bead : beads) {
        if (spread > 0.0) {
          bead.velocity += spread * Vec3(random.normal(), random.normal(), random.normal());
        }
        scene.particles.push_back(bead);
      }
    }
  }

  void read_recording(const json& r, SceneJob& job) {
    if (r.contains("trajectories")) {
      const json& t = r["trajectories"];
      for (std::size_t k = 0; k < t["ids"].size(); ++k) {
        const auto id = t["ids"][k].get<std::uint64_t>();
        if (id >= job.scene.particles.size()) {
          fail(json_pointer({"record", "trajectories", "ids", std::to_string(k)}),
               "no particle " + std::to_string(id) + " (the scene has " +
                   std::to_string(job.scene.particles.size()) + ", ids from 0)");
        }
        job.recording.trajectory_ids.push_back(static_cast<std::uint32_t>(id));
      }
      job.recording.trajectory_every = t.value("every", 0.0);
    }
    if (r.contains("energy")) job.recording.energy_every = r["energy"].value("every", 0.0);
    job.recording.final_state = r.value("final_state", true);
  }

  JsonDocument doc_;
  std::map<std::string, contact::Material> materials_;
  std::map<std::string, std::size_t> species_index_;
  std::map<std::string, std::size_t> wall_material_index_;
};

}  // namespace

SceneJob load_scene_job(const std::string& path) {
  JsonDocument document = read_json_file(path);
  validate(document, scene_schema_text());
  return SceneReader(std::move(document)).read();
}

}  // namespace study
