#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace plot {

// A point of the drum's cross-section plane: x horizontal, z up [m], drum axis at the origin.
struct SectionPoint {
  double x = 0.0;
  double z = 0.0;
};

// A bead cut by the section plane, drawn as a filled circle of its own radius.
struct SectionCircle {
  double x = 0.0;       // [m]
  double z = 0.0;       // [m]
  double radius = 0.0;  // [m]
  std::uint8_t species = 0;
};

// The mid cross-section of a drum at one moment. The caller picks the beads (those of a thin slab
// around mid-width) and the paddles' outlines in the same plane.
struct SectionPicture {
  double drum_radius = 0.0;                        // [m]
  std::vector<std::vector<SectionPoint>> paddles;  // closed outlines (last point joins the first)
  std::vector<SectionCircle> beads;
  std::string title;  // e.g. "t = 12.5 s, 8 rpm"
  // The legend: the name of species 0, 1, ... beside its colour (none drawn when empty).
  std::vector<std::string> species_names;
  int size_px = 800;  // the picture is size_px x size_px
};

// The colour of a species in pictures, as 0xRRGGBB: species 0 blue and species 1 red, the ends
// of ParaView's default colour map (Cool to Warm) over a species array of 0 and 1, so that a
// section picture and the snapshots in ParaView colour a species alike; then further distinct
// colours.
std::uint32_t species_colour(std::uint8_t species);

// The gnuplot commands write_section_picture renders (without the output settings).
std::string section_picture_commands(const SectionPicture& picture);

// Draws the drum circle, the paddles (grey) and the beads coloured by species, with equal scales
// on both axes and no axes, into a PNG. A non-positive drum radius or bead radius is a
// drumix::Error::Kind::kInternal error; I/O and gnuplot failures as plot::render.
void write_section_picture(const SectionPicture& picture, const std::filesystem::path& png);

}  // namespace plot
