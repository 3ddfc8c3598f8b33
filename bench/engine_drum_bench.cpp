// Engine throughput on the study's drum (issue 3): a settled bed in a closed cylinder 280 mm x
// 140 mm rotating at 8 rpm, glass beads on an acrylic wall, hooke + tangential history, the
// Rayleigh time step (20 %). One core. Prints one line per case:
//   drumix CASE particles=N steps=S seconds=T particle_steps_per_s=X engine_bytes_per_particle=B
//          neighbour_pairs_per_particle=P builds=K peak_rss_MiB=M
// Usage: engine_drum_bench [mono_plain|bi_plain|all] [--steps N] [--settle SECONDS]
//                          [--from-dump FILE] [--write-dump FILE] [--skin METRES] [--meshes DIR]
//                          [--threads T] [--no-lanes]
// --meshes DIR takes the drum from LIGGGHTS' own STL files in DIR (drum.stl, and shaft.stl plus
// paddles.stl for configuration C, as bench/liggghts/decks/make_geometry.py writes them), all
// rotating together, instead of the analytic cylinder and end disks.
// The bed is either our own (FCC lattice, settled for --settle seconds with the drum still) or,
// with --from-dump, the settled bed LIGGGHTS wrote (bench/liggghts/run_reference.sh leaves
// settled_CASE.dump: id type x y z radius), so both engines rotate the very same bed.
// bench/drum_vs_liggghts.sh runs it beside LIGGGHTS-PUBLIC that way.
// --write-dump FILE writes our settled bed in that format, so later runs skip the settling.
// --no-lanes computes the pair forces one contact at a time even on an AVX2 CPU (lanes=0 in the
// output line), for the speed-up of the four-at-a-time lanes; both print the same state_hash.
// cpu_seconds= and particle_steps_per_cpu_s= count the process's CPU time instead of the wall
// clock's: on a loaded machine they give the engine's own speed (with T threads, the CPU time of
// all of them).
// state_hash= is an FNV-1a hash of the final positions, velocities and angular velocities in
// particle-id order: two builds or thread counts that step bit-identically print the same hash.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <filesystem>

#include "bed_dump.h"
#include "dem/drum.h"
#include "dem/engine.h"
#include "dem/insertion.h"
#include "fnv_hash.h"
#include "geometry/stl.h"
#include "geometry/triangle_mesh.h"
#include "mixing/particle_file.h"
#include "peak_memory.h"

namespace {

using drumix::Vec3;

double g_skin = 0.002;
int g_threads = 1;
bool g_lanes = true;
constexpr double kDrumRadius = 0.14;
constexpr double kDrumWidth = 0.14;

struct Case {
  std::string name;
  std::size_t large;  // 10 mm beads, species 0, loaded at x < 0
  std::size_t small;  // 5 mm beads, species 1, at x > 0 (or 10 mm when mono)
  bool bidisperse;
};

// The LIGGGHTS reference case's counts (bench/liggghts/README.md): 70 % fill at packing 0.6, 1:1
// volume.
const Case kMono{"mono_plain", 3457, 3457, false};
const Case kBi{"bi_plain", 3457, 27660, true};
const Case kMonoC{"mono_C", 3457, 3457, false};
const Case kBiC{"bi_C", 3457, 27660, true};

// A rigid wall from an STL file of the LIGGGHTS anchors (metres, drum frame), still until the
// rotation is switched on.
dem::Wall mesh_wall(const std::filesystem::path& file) {
  dem::Wall wall;
  wall.name = file.stem().string();
  wall.material = 0;
  wall.motion.origin = Vec3::Zero();
  wall.motion.axis = Vec3::UnitY();
  wall.motion.spin.start_time = 1e9;
  for (const auto& t : geometry::build_mesh(geometry::read_stl(file.string()).triangles)) {
    wall.elements.push_back(t);
  }
  return wall;
}

dem::Scene drum_scene(const Case& c, const std::string& dump, const std::string& meshes) {
  dem::Scene scene;
  const contact::Material glass{2700.0, 1e7, 0.22};
  const contact::Material acrylic{1800.0, 1e7, 0.35};
  scene.species = {{"glass-a", glass}, {"glass-b", glass}};
  scene.wall_materials = {acrylic};
  const contact::PairCoefficients bead_bead{0.67, 0.95, 0.0, 0.0};
  const contact::PairCoefficients bead_wall{0.67, 0.8, 0.0, 0.0};
  scene.particle_pairs = {{bead_bead, bead_bead}, {bead_bead, bead_bead}};
  scene.wall_pairs = {{bead_wall}, {bead_wall}};
  scene.contact.params.of<contact::NormalHooke>().characteristic_velocity = 2.0;  // as the anchors
  scene.neighbours.skin = g_skin;  // 2 mm as the anchors unless --skin
  dem::DrumShape drum;
  drum.radius = kDrumRadius;
  drum.width = kDrumWidth;
  drum.spin.start_time = 1e9;  // still while settling; set before rotating
  scene.walls = dem::drum_walls(drum);
  if (!meshes.empty()) {
    scene.walls.clear();
    for (const char* name : {"drum.stl", "shaft.stl", "paddles.stl"}) {
      const auto file = std::filesystem::path(meshes) / name;
      if (std::filesystem::exists(file)) scene.walls.push_back(mesh_wall(file));
    }
  }

  if (!dump.empty()) {
    // Types 1 and 2 of the anchors are species 0 (x < 0) and 1 (x > 0).
    const auto frames = mixing::read_particle_file(dump, mixing::ParticleFileFormat::kLiggghts);
    const auto& bed = frames.back().bed;
    for (std::size_t i = 0; i < bed.size(); ++i) {
      scene.particles.push_back(
          {bed.positions[i], Vec3::Zero(), Vec3::Zero(), bed.radii[i], bed.species[i]});
    }
    return scene;
  }
  drumix::Random random(2026);
  const double r_large = 0.005;
  const double r_small = c.bidisperse ? 0.0025 : 0.005;
  const auto in_drum = [](double r, double side) {
    return [r, side](const Vec3& x) {
      return std::hypot(x.x(), x.z()) < kDrumRadius - 1.05 * r && side * x.x() > 1.05 * r &&
             x.y() > 1.05 * r && x.y() < kDrumWidth - 1.05 * r;
    };
  };
  const Vec3 lower(-kDrumRadius, 0, -kDrumRadius);
  const Vec3 upper(kDrumRadius, kDrumWidth, kDrumRadius);
  for (const auto& b :
       dem::lattice_fill(c.large, r_large, 0, lower, upper, in_drum(r_large, -1), random, 1.02)) {
    scene.particles.push_back(b);
  }
  for (const auto& b :
       dem::lattice_fill(c.small, r_small, 1, lower, upper, in_drum(r_small, 1), random, 1.02)) {
    scene.particles.push_back(b);
  }
  return scene;
}

// CPU time of this process (all its threads) [s]: on a loaded machine it counts only the time
// the benchmark ran, where the wall clock also counts the time other processes had the core.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// FNV-1a over every bead's position, velocity and angular velocity, by id.
std::uint64_t state_hash(const dem::Particles& p) {
  std::vector<std::size_t> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) by_id[p.id[i]] = i;
  bench::FnvHash h;
  for (const std::size_t i : by_id) {
    for (const Vec3* v : {&p.position[i], &p.velocity[i], &p.angular_velocity[i]}) {
      const double xyz[3] = {v->x(), v->y(), v->z()};
      h.add(xyz, sizeof xyz);
    }
  }
  return h.value();
}

void run_case(const Case& c, std::uint64_t steps, double settle, const std::string& dump,
              const std::string& meshes, const std::string& write_to) {
  dem::Scene scene = drum_scene(c, dump, meshes);
  scene.lane_forces = g_lanes;
  if (!dump.empty()) settle = 0.0;
  // Settle without rotation, then restart the same bed with the drum turning at 8 rpm from t = 0
  // of the new engine, as the anchors restart LIGGGHTS from the settled bed.
  auto settling = dem::make_engine(scene);
  settling->run(static_cast<std::uint64_t>(settle / settling->time_step()));
  const auto& settled = settling->particles();
  scene.particles.clear();
  for (std::size_t i = 0; i < settled.size(); ++i) {
    scene.particles.push_back({settled.position[i], settled.velocity[i],
                               settled.angular_velocity[i], settled.radius[i], settled.species[i]});
  }
  const double kinetic = settling->energy().translational;
  if (!write_to.empty()) bench::write_bed_dump(write_to, settled);
  settling.reset();
  for (auto& wall : scene.walls) wall.motion.spin = {0.0, 0.0, 8.0 * 2.0 * std::numbers::pi / 60.0};
  auto engine = dem::make_engine(scene);
  engine->set_threads(g_threads);
  engine->run(200);  // warm-up, as the anchors' 200-step run
  const auto builds_before = engine->neighbour_builds();
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  engine->run(steps);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_seconds = process_cpu_seconds() - cpu_start;
  const double n = static_cast<double>(engine->particles().size());
  std::printf(
      "drumix %s threads=%d lanes=%d particles=%zu steps=%llu seconds=%.3f "
      "particle_steps_per_s=%.4g "
      "engine_bytes_per_particle=%.0f neighbour_pairs_per_particle=%.2f "
      "contacts_per_particle=%.2f wall_contacts=%zu "
      "builds=%llu settled_kinetic_J=%.3g dt=%.5g bed=%s state_hash=%016llx peak_rss_MiB=%.1f "
      "cpu_seconds=%.3f particle_steps_per_cpu_s=%.4g\n",
      c.name.c_str(), engine->threads(), engine->uses_lanes() ? 1 : 0, engine->particles().size(),
      static_cast<unsigned long long>(steps), seconds, n * static_cast<double>(steps) / seconds,
      static_cast<double>(engine->memory_bytes()) / n,
      static_cast<double>(engine->neighbour_pairs()) / n,
      static_cast<double>(engine->contacts().size()) / n, engine->wall_contact_count(),
      static_cast<unsigned long long>(engine->neighbour_builds() - builds_before), kinetic,
      engine->time_step(), dump.empty() ? "lattice" : "liggghts-dump",
      static_cast<unsigned long long>(state_hash(engine->particles())), bench::peak_resident_mib(),
      cpu_seconds, n * static_cast<double>(steps) / cpu_seconds);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string which = "all";
  long long steps = -1;
  double settle = 0.4;
  std::string dump;
  std::string meshes;
  std::string write_to;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) {
      steps = std::atoll(argv[++a]);
    } else if (!std::strcmp(argv[a], "--meshes") && a + 1 < argc) {
      meshes = argv[++a];
    } else if (!std::strcmp(argv[a], "--skin") && a + 1 < argc) {
      g_skin = std::atof(argv[++a]);
    } else if (!std::strcmp(argv[a], "--from-dump") && a + 1 < argc) {
      dump = argv[++a];
    } else if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) {
      g_threads = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--no-lanes")) {
      g_lanes = false;
    } else if (!std::strcmp(argv[a], "--write-dump") && a + 1 < argc) {
      write_to = argv[++a];
    } else if (!std::strcmp(argv[a], "--settle") && a + 1 < argc) {
      settle = std::atof(argv[++a]);
    } else {
      which = argv[a];
    }
  }
  const bool configuration_c = which == kMonoC.name || which == kBiC.name;
  if (which != "all" && which != kMono.name && which != kBi.name && !configuration_c) {
    std::fprintf(stderr,
                 "usage: engine_drum_bench [mono_plain|bi_plain|mono_C|bi_C|all] "
                 "[--steps N] [--settle SECONDS] [--from-dump FILE] [--write-dump FILE] [--meshes "
                 "DIR] [--threads T] [--no-lanes]\n");
    return 2;
  }
  if (configuration_c && meshes.empty()) {
    std::fprintf(stderr, "engine_drum_bench: configuration C needs --meshes DIR (paddles)\n");
    return 2;
  }
  if (!dump.empty() && which == "all") {
    std::fprintf(stderr, "engine_drum_bench: --from-dump needs one case\n");
    return 2;
  }
  for (const Case* c : {&kMono, &kBi, &kMonoC, &kBiC}) {
    if (which != c->name &&
        !(which == "all" && !configuration_c && c->name.find("_C") == std::string::npos)) {
      continue;
    }
    run_case(*c, steps > 0 ? steps : (c->bidisperse ? 1000 : 2000), settle, dump, meshes, write_to);
  }
  return 0;
}
