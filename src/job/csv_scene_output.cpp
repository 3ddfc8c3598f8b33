#include "job/csv_scene_output.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/safe_file.h"

namespace job {

CsvSceneOutput::CsvSceneOutput(std::filesystem::path folder) : folder_(std::move(folder)) {
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec) throw drumix::Error(folder_.string(), "cannot create the output folder: " + ec.message());
}

std::ofstream& CsvSceneOutput::open(std::ofstream& stream, const std::string& name,
                                    const char* header) {
  if (!stream.is_open()) {
    const auto path = folder_ / (name + ".tmp");
    stream.open(path);
    if (!stream) throw drumix::Error(path.string(), "cannot write the file");
    // Round-trip precision: a CSV value reads back as the same double.
    stream << header << "\n";
    written_.push_back(name);
  }
  return stream;
}

void CsvSceneOutput::trajectory(double time, std::uint32_t id, const dem::Particles& p,
                                std::size_t i) {
  auto& out = open(trajectories_, "trajectories.csv", "t,id,x,y,z,vx,vy,vz,wx,wy,wz");
  const auto& x = p.position[i];
  const auto& v = p.velocity[i];
  const auto& w = p.angular_velocity[i];
  out << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", time, id, x.x(), x.y(), x.z(), v.x(),
                     v.y(), v.z(), w.x(), w.y(), w.z());
}

void CsvSceneOutput::energy(double time, const dem::EnergyBudget& e) {
  auto& out = open(energy_, "energy.csv",
                   "t,translational,rotational,elastic,gravitational,total,work_by_walls,"
                   "dissipated");
  out << fmt::format("{},{},{},{},{},{},{},{}\n", time, e.translational, e.rotational, e.elastic,
                     e.gravitational, e.total(), e.work_by_walls, e.dissipated);
}

void CsvSceneOutput::final_state(const dem::Particles& p) {
  auto& out = open(final_state_, "final_state.csv", "id,type,x,y,z,vx,vy,vz,wx,wy,wz,radius");
  // By id, so the file does not depend on the engine's internal order.
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[p.id[i]] = i;
  for (const auto i : order) {
    const auto& x = p.position[i];
    const auto& v = p.velocity[i];
    const auto& w = p.angular_velocity[i];
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", p.id[i], p.species[i] + 1, x.x(),
                       x.y(), x.z(), v.x(), v.y(), v.z(), w.x(), w.y(), w.z(), p.radius[i]);
  }
}

std::vector<std::filesystem::path> CsvSceneOutput::commit() {
  std::vector<std::filesystem::path> paths;
  for (auto* stream : {&trajectories_, &energy_, &final_state_}) {
    if (stream->is_open()) {
      stream->flush();
      if (!*stream) throw drumix::Error(folder_.string(), "writing the output failed");
      stream->close();
    }
  }
  for (const auto& name : written_) {
    const auto target = folder_ / name;
    drumix::commit_file(folder_ / (name + ".tmp"), target);
    paths.push_back(target);
  }
  return paths;
}

}  // namespace job
