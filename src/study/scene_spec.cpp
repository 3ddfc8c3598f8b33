#include "study/scene_spec.h"

#include <fmt/format.h>

#include <map>
#include <set>
#include <string_view>
#include <type_traits>

#include "contact/materials.h"
#include "contact/model_table.h"
#include "core/error.h"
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

  SceneSpec read() {
    const json& root = doc_.root;
    SceneSpec spec;
    spec.file = doc_.path;
    spec.name = root["name"].get<std::string>();
    spec.duration = root["duration"].get<double>();
    spec.seed = root.value("seed", 0ull);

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
      spec.species.push_back({name, materials_.at(material)});
    }

    read_contact(root.value("contact", json::object()), spec.contact);
    for (const auto& [name, material] : materials_) {
      try {
        contact::check_material(material, spec.contact.material_checks);
      } catch (const drumix::Error& e) {
        fail(json_pointer({"materials", name}), e.message());
      }
    }
    if (root.contains("gravity")) spec.gravity = vec3(root["gravity"]);
    if (root.contains("time_step")) {
      const json& dt = root["time_step"];
      if (dt.contains("value") && dt.contains("rayleigh_fraction")) {
        fail("/time_step", "give either value or rayleigh_fraction, not both");
      }
      spec.time_step = dt.value("value", 0.0);
      spec.rayleigh_fraction = dt.value("rayleigh_fraction", 0.2);
    }
    if (root.contains("neighbour")) {
      const json& n = root["neighbour"];
      if (n.contains("skin")) spec.skin = n["skin"].get<double>();
      spec.reorder = n.value("reorder", true);
    }

    if (root.contains("walls")) read_walls(root["walls"], spec);
    read_interactions(root.value("interactions", json::object()), spec);
    read_particles(root["particles"], spec);
    read_recording(root.value("record", json::object()), spec);
    return spec;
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

  void read_contact(const json& c, SceneContact& settings) {
    settings.models =
        contact::parse_model_selection(c.value("normal", "hooke"), c.value("tangential", "history"),
                                       c.value("rolling", "none"), doc_.path + ": /contact");
    settings.models.cohesion = contact::parse_cohesion_model(c.value("cohesion", "off"),
                                                             doc_.path + ": /contact/cohesion");
    // Each model's settings by the keys it declares (kParamKeys), read as the type the model
    // keeps them in.
    contact::ModelParams types;
    types.for_each_key([&](std::string_view key, auto& value) {
      const std::string name(key);
      if (c.contains(name)) {
        settings.params[name] = c[name].get<std::remove_reference_t<decltype(value)>>();
      }
    });
    settings.material_checks.soft_particles = c.value("soft_particles", false);
    settings.material_checks.hard_particles = c.value("hard_particles", false);
    settings.keep_separated_history = c.value("separated_history", "clear") != "clear";
  }

  std::size_t wall_material(const std::string& name, const std::string& pointer, SceneSpec& scene) {
    if (!materials_.count(name))
      fail(pointer, "unknown material '" + name + "'" + known(materials_));
    const auto it = wall_material_index_.find(name);
    if (it != wall_material_index_.end()) return it->second;
    scene.wall_materials.push_back(materials_.at(name));
    wall_material_index_[name] = scene.wall_materials.size() - 1;
    return scene.wall_materials.size() - 1;
  }

  void read_walls(const json& walls, SceneSpec& scene) {
    const std::set<std::string> shapes{"plane", "disk", "cylinder", "box", "stl"};
    std::set<std::string> names;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const json& j = walls[w];
      const std::string at = json_pointer({"walls", std::to_string(w)});
      SceneWall wall;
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
      wall.shape_pointer = sp;
      if (shape == "plane") {
        wall.shape = PlaneShape{vec3(s["point"]), direction(s["normal"], sp + "/normal")};
      } else if (shape == "disk") {
        wall.shape = DiskShape{vec3(s["center"]), direction(s["normal"], sp + "/normal"),
                               s["radius"].get<double>()};
      } else if (shape == "cylinder") {
        wall.shape = CylinderShape{vec3(s["origin"]), direction(s["axis"], sp + "/axis"),
                                   s["radius"].get<double>(), s["length"].get<double>()};
      } else if (shape == "box") {
        const Vec3 half = vec3(s["half_extents"]);
        if (!(half.array() > 0.0).all()) fail(sp + "/half_extents", "must be positive");
        const Vec3 deg = s.contains("rotation_deg") ? vec3(s["rotation_deg"]) : Vec3::Zero();
        wall.shape = BoxShape{vec3(s["center"]), half, deg};
      } else {
        wall.shape = StlShape{s["file"].get<std::string>(), s.value("scale", 1.0)};
      }
      if (j.contains("rotation")) {
        const json& r = j["rotation"];
        WallRotation rotation;
        rotation.origin = r.contains("origin") ? vec3(r["origin"]) : Vec3::Zero();
        rotation.axis = direction(r["axis"], at + "/rotation/axis");
        rotation.rpm = r["rpm"].get<double>();
        rotation.start_time = r.value("start_time", 0.0);
        rotation.ramp_time = r.value("ramp_time", 0.0);
        wall.rotation = rotation;
      }
      if (j.contains("removal_time")) wall.removal_time = j["removal_time"].get<double>();
      scene.walls.push_back(std::move(wall));
    }
  }

  std::uint8_t species_of(const std::string& name, const std::string& pointer) const {
    const auto it = species_index_.find(name);
    if (it == species_index_.end())
      fail(pointer, "unknown species '" + name + "'" + known(species_index_));
    return static_cast<std::uint8_t>(it->second);
  }

  void read_interactions(const json& j, SceneSpec& scene) {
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

  void read_particles(const json& blocks, SceneSpec& scene) {
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const std::string at = json_pointer({"particles", std::to_string(b)});
      if (blocks[b].contains("explicit")) {
        const json& list = blocks[b]["explicit"];
        std::vector<SceneParticle> beads;
        for (std::size_t k = 0; k < list.size(); ++k) {
          const json& p = list[k];
          const std::string pk = at + "/explicit/" + std::to_string(k);
          SceneParticle bead;
          bead.species = species_of(p["species"].get<std::string>(), pk + "/species");
          bead.radius = p["radius"].get<double>();
          bead.position = vec3(p["position"]);
          check_coordinates(bead.position, pk + "/position");
          if (p.contains("velocity")) bead.velocity = vec3(p["velocity"]);
          if (p.contains("angular_velocity")) bead.angular_velocity = vec3(p["angular_velocity"]);
          beads.push_back(bead);
        }
        particle_count_ += beads.size();
        scene.particles.emplace_back(std::move(beads));
        continue;
      }
      const json& l = blocks[b]["lattice"];
      SceneLattice lattice;
      lattice.pointer = at + "/lattice";
      const std::string& pl = lattice.pointer;
      lattice.radius = l["radius"].get<double>();
      lattice.lower = vec3(l["box"]["lower"]);
      lattice.upper = vec3(l["box"]["upper"]);
      check_coordinates(lattice.lower, pl + "/box/lower");
      check_coordinates(lattice.upper, pl + "/box/upper");
      if (!(lattice.lower.array() < lattice.upper.array()).all()) {
        fail(pl + "/box", "needs lower < upper");
      }
      lattice.count = l["count"].get<std::size_t>();
      // An unknown species of a lattice is reported at the lattice, as its other problems are.
      try {
        lattice.species = species_of(l["species"].get<std::string>(), pl + "/species");
      } catch (const drumix::Error& e) {
        fail(pl, e.message());
      }
      lattice.spacing_factor = l.value("spacing_factor", 1.05);
      lattice.jitter = l.value("jitter", 0.9);
      if (l.contains("velocity")) lattice.velocity = vec3(l["velocity"]);
      lattice.velocity_spread = l.value("velocity_spread", 0.0);
      particle_count_ += lattice.count;
      scene.particles.emplace_back(std::move(lattice));
    }
  }

  void read_recording(const json& r, SceneSpec& spec) {
    if (r.contains("trajectories")) {
      const json& t = r["trajectories"];
      for (std::size_t k = 0; k < t["ids"].size(); ++k) {
        const auto id = t["ids"][k].get<std::uint64_t>();
        if (id >= particle_count_) {
          fail(json_pointer({"record", "trajectories", "ids", std::to_string(k)}),
               "no particle " + std::to_string(id) + " (the scene has " +
                   std::to_string(particle_count_) + ", ids from 0)");
        }
        spec.recording.trajectory_ids.push_back(static_cast<std::uint32_t>(id));
      }
      spec.recording.trajectory_every = t.value("every", 0.0);
    }
    if (r.contains("energy")) spec.recording.energy_every = r["energy"].value("every", 0.0);
    spec.recording.final_state = r.value("final_state", true);
  }

  JsonDocument doc_;
  std::map<std::string, contact::Material> materials_;
  std::map<std::string, std::size_t> species_index_;
  std::map<std::string, std::size_t> wall_material_index_;
  std::size_t particle_count_ = 0;  // beads of every block, explicit and lattice
};

}  // namespace

SceneSpec load_scene_spec(const std::string& path) {
  JsonDocument document = read_json_file(path);
  validate(document, scene_schema_text());
  return SceneReader(std::move(document)).read();
}

}  // namespace study
