#include "job/drum_job_output.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/safe_file.h"
#include "job/drum_scene.h"
#include "plot/section_picture.h"

namespace job {

namespace fs = std::filesystem;

void write_section_picture(const study::DrumJob& job, const dem::Engine& engine,
                           double rotation_time, const fs::path& png) {
  const dem::DrumShape drum = drum_shape(job);
  geometry::WallMotion motion;
  motion.axis = drumix::Vec3::UnitY();
  motion.spin = drum.spin;
  const Eigen::Matrix3d rotation = motion.rotation(engine.time());
  plot::SectionPicture picture;
  picture.drum_radius = drum.radius;
  picture.title =
      fmt::format("{}: t = {:.2f} s, {:g} rpm", job.name, rotation_time, job.rotation.rpm);
  const auto to_section = [&](const drumix::Vec3& body) {
    const drumix::Vec3 world = rotation * body;
    return plot::SectionPoint{world.x(), world.z()};
  };
  if (drum.shaft_radius > 0.0) {
    std::vector<plot::SectionPoint> shaft;
    for (int k = 0; k < 32; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 32.0;
      shaft.push_back(to_section(drum.shaft_radius * drumix::Vec3(std::cos(a), 0.0, std::sin(a))));
    }
    picture.paddles.push_back(shaft);
  }
  for (const auto& wall : dem::drum_walls(drum)) {
    for (const auto& element : wall.elements) {
      const auto* box = std::get_if<geometry::OrientedBox>(&element);
      if (!box) continue;
      const drumix::Vec3 u = box->axes.col(0) * box->half_extents[0];
      const drumix::Vec3 w = box->axes.col(2) * box->half_extents[2];
      const drumix::Vec3 c = box->center;
      picture.paddles.push_back({to_section(c - u - w), to_section(c + u - w),
                                 to_section(c + u + w), to_section(c - u + w)});
    }
  }
  // The species' names as the scene gives them, with their diameters.
  const auto names = species_names(job);
  for (std::size_t s = 0; s < names.size(); ++s) {
    picture.species_names.push_back(
        fmt::format("{}, {:g} mm", names[s], 1000.0 * job.bed.diameters[s]));
  }
  const auto& p = engine.particles();
  const double large = 0.5 * std::max(job.bed.diameters[0], job.bed.diameters[1]);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.position[i].y() - 0.5 * drum.width) > large) continue;
    picture.beads.push_back({p.position[i].x(), p.position[i].z(), p.radius[i], p.species[i]});
  }
  plot::write_section_picture(picture, png);
}

DrumJobOutput::DrumJobOutput(const study::DrumJob& job, fs::path folder,
                             const JobResumeState* resume)
    : job_(settled_longer(job, resume ? resume->settle_extensions : 0)),
      folder_(std::move(folder)) {
  std::error_code error;
  fs::create_directories(folder_, error);
  if (error) throw drumix::Error(folder_.string(), "cannot create the folder: " + error.message());
  const fs::path partial = folder_ / "samples.csv.partial";
  // The lines of the stopped run before the resumed one's first sample are kept.
  std::vector<std::string> kept;
  if (resume) {
    const double first_new = resume->resume_sample_time(job);
    std::ifstream old(partial);
    std::string line;
    std::getline(old, line);  // header
    while (std::getline(old, line)) {
      if (!line.empty() && std::stod(line.substr(0, line.find(','))) < first_new - 1e-9) {
        kept.push_back(line);
      }
    }
  }
  csv_.open(partial, std::ios::trunc);
  if (!csv_) throw drumix::Error(partial.string(), "cannot write");
  csv_ << "t,index,region,value\n";
  for (const auto& line : kept) csv_ << line << "\n";
  if (job_.snapshots.every > 0.0) {
    if (resume && resume->next_snapshot > 0) {
      series_.emplace(store::SnapshotSeries::resume(
          folder_, (static_cast<double>(resume->next_snapshot) - 0.5) * job_.snapshots.every));
    } else {
      series_.emplace(folder_);
    }
    // Fine enough that the mantle reads as round (a 140 mm radius in 4.6 mm chords), coarse
    // enough that the walls weigh a few per cent of a frame.
    constexpr int kSegments = 96;
    for (const auto& wall : drum_job_walls(job_)) {
      geometry::SurfaceMesh mesh;
      for (const auto& element : wall.elements) geometry::append_surface(element, kSegments, mesh);
      wall_motions_.push_back(wall.motion);
      wall_meshes_.push_back(std::move(mesh));
    }
  }
}

void DrumJobOutput::settling_prolonged(const study::DrumJob& as_run, const std::string&) {
  job_ = as_run;
  wall_motions_.clear();
  for (const auto& wall : drum_job_walls(job_)) wall_motions_.push_back(wall.motion);
}

void DrumJobOutput::samples(double, const std::vector<Sample>& samples) {
  for (const auto& s : samples) {
    csv_ << fmt::format("{:.6g},{},{},{:.17g}\n", s.t, s.index, s.region, s.value);
    all_.push_back(s);
  }
  // Into the kernel at once: a run killed later (kill -9 included) keeps every row up to here,
  // so the resumed run's samples.csv holds the whole series, as the database does.
  csv_.flush();
}

void DrumJobOutput::snapshot(double rotation_time, const dem::Engine& engine) {
  const auto& p = engine.particles();
  if (series_) {
    store::SnapshotFrame frame;
    frame.time = rotation_time;
    frame.positions = p.position;
    frame.velocities = p.velocity;
    frame.radii = p.radius;
    frame.species = p.species;
    frame.ids = p.id;
    for (std::size_t w = 0; w < wall_meshes_.size(); ++w) {
      const geometry::Pose pose = wall_motions_[w].pose(engine.time());
      const auto first = static_cast<std::uint32_t>(frame.wall_points.size());
      for (const auto& point : wall_meshes_[w].points) {
        frame.wall_points.push_back(pose.to_world(point));
      }
      for (const auto& t : wall_meshes_[w].triangles) {
        frame.wall_triangles.push_back({first + t[0], first + t[1], first + t[2]});
        frame.wall_parts.push_back(static_cast<std::uint32_t>(w));
      }
    }
    series_->append(frame);
  }
  if (job_.snapshots.pictures) {
    const fs::path png = folder_ / "sections" / fmt::format("section_{:08.3f}.png", rotation_time);
    fs::create_directories(png.parent_path());
    write_section_picture(job_, engine, rotation_time, png);
    pictures_.push_back(png);
  }
}

std::vector<fs::path> DrumJobOutput::commit() {
  csv_.close();
  if (!csv_) throw drumix::Error((folder_ / "samples.csv").string(), "writing failed");
  drumix::commit_file(folder_ / "samples.csv.partial", folder_ / "samples.csv");
  std::vector<fs::path> files{folder_ / "samples.csv"};
  if (series_) {
    series_->close();
    files.push_back(series_->h5_path());
    files.push_back(series_->xdmf_path());
    if (fs::exists(series_->walls_xdmf_path())) files.push_back(series_->walls_xdmf_path());
  }
  if (!pictures_.empty()) files.push_back(folder_ / "sections");
  return files;
}

}  // namespace job
