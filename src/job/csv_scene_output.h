#pragma once

#include <filesystem>
#include <fstream>
#include <vector>

#include "job/scene_run.h"

namespace job {

// Writes a scene run into a folder:
//   trajectories.csv  t,id,x,y,z,vx,vy,vz,wx,wy,wz            [s, m, m/s, rad/s]
//   energy.csv        t,translational,rotational,elastic,gravitational,total,work_by_walls,
//                     dissipated                               [s, J]
//   final_state.csv   id,type,x,y,z,vx,vy,vz,wx,wy,wz,radius   (type = species + 1, so
//                     `drumix index` reads it)
// Each file is written under a temporary name and renamed by commit(), so an interrupted run
// never leaves a file that looks complete.
class CsvSceneOutput final : public SceneSink {
 public:
  // Creates the folder; throws drumix::Error when it cannot.
  explicit CsvSceneOutput(std::filesystem::path folder);

  void trajectory(double time, std::uint32_t id, const dem::Particles& particles,
                  std::size_t index) override;
  void energy(double time, const dem::EnergyBudget& budget) override;
  void final_state(const dem::Particles& particles) override;

  // Flushes and renames the files into place; returns their final paths.
  std::vector<std::filesystem::path> commit();

 private:
  std::ofstream& open(std::ofstream& stream, const std::string& name, const char* header);

  std::filesystem::path folder_;
  std::ofstream trajectories_;
  std::ofstream energy_;
  std::ofstream final_state_;
  std::vector<std::string> written_;
};

}  // namespace job
