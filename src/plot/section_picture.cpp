#include "plot/section_picture.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <iterator>

#include "core/error.h"
#include "plot/gnuplot.h"

namespace plot {

std::uint32_t species_colour(std::uint8_t species) {
  // ParaView 5's Cool to Warm ends first (its RGB points (0.231, 0.298, 0.753) and
  // (0.706, 0.016, 0.150)); the rest from a palette that stays distinguishable for common colour
  // blindness (Okabe–Ito).
  static constexpr std::array<std::uint32_t, 8> kColours = {0x3B4CC0, 0xB40426, 0x009E73, 0xE69F00,
                                                            0xCC79A7, 0x56B4E9, 0xF0E442, 0x000000};
  return kColours[species % kColours.size()];
}

namespace {

std::string picture_commands(const SectionPicture& picture, const std::string& where) {
  const auto internal = [&](const std::string& message) {
    return drumix::Error(where, message, drumix::Error::Kind::kInternal);
  };
  const double r = picture.drum_radius;
  if (!(r > 0.0) || !std::isfinite(r)) {
    throw internal(fmt::format("drum radius {} m is not positive", r));
  }

  std::string commands;
  auto out = std::back_inserter(commands);
  // Equal scales, the drum filling the frame with a small rim, and nothing but the drawing.
  const double half = 1.04 * r;
  fmt::format_to(out,
                 "set size ratio -1\nunset border\nunset tics\nunset key\n"
                 "set lmargin 0\nset rmargin 0\nset bmargin 0\n"
                 "set xrange [{0}:{1}]\nset yrange [{0}:{1}]\nset title {2}\n",
                 -half, half, quoted(picture.title));
  fmt::format_to(out,
                 "set object 1 circle at 0,0 size {} front fillstyle empty border "
                 "lc rgb '#202020' lw 3\n",
                 r);
  int object = 2;
  for (const auto& outline : picture.paddles) {
    if (outline.size() < 3) continue;
    fmt::format_to(out, "set object {} polygon from {},{}", object++, outline[0].x, outline[0].z);
    for (std::size_t i = 1; i < outline.size(); ++i) {
      fmt::format_to(out, " to {},{}", outline[i].x, outline[i].z);
    }
    // gnuplot polygons must end where they start.
    fmt::format_to(out,
                   " to {},{} front fillcolor rgb '#9A9A9A' fillstyle solid 1.0 border "
                   "lc rgb '#404040' lw 1\n",
                   outline[0].x, outline[0].z);
  }
  // The legend in the top left corner, outside the drum's circle: a disc of each species' colour
  // and its name.
  for (std::size_t s = 0; s < picture.species_names.size(); ++s) {
    fmt::format_to(out,
                   "set label {} {} at graph 0.03, graph {} left front point pt 7 ps 2.5 "
                   "lc rgb '#{:06X}' offset character 1.5, 0\n",
                   s + 1, quoted(picture.species_names[s]), 0.97 - 0.045 * static_cast<double>(s),
                   species_colour(static_cast<std::uint8_t>(s)));
  }

  if (picture.beads.empty()) {
    commands += "plot NaN notitle\n";
  } else {
    commands += "$beads << EOD\n";
    for (const SectionCircle& bead : picture.beads) {
      if (!(bead.radius > 0.0)) {
        throw internal(
            fmt::format("bead at ({}, {}) has radius {} m", bead.x, bead.z, bead.radius));
      }
      // Nine significant digits place a bead to well under a pixel and keep the script small.
      fmt::format_to(out, "{:.9g} {:.9g} {:.9g} {}\n", bead.x, bead.z, bead.radius,
                     species_colour(bead.species));
    }
    commands +=
        "EOD\n"
        "plot $beads using 1:2:3:4 with circles lc rgb variable fillstyle solid 1.0 noborder\n";
  }
  return commands;
}

}  // namespace

std::string section_picture_commands(const SectionPicture& picture) {
  return picture_commands(picture, "section picture");
}

void write_section_picture(const SectionPicture& picture, const std::filesystem::path& png) {
  render(picture_commands(picture, png.string()), png, Format::kPng,
         Size{picture.size_px, picture.size_px});
}

}  // namespace plot
