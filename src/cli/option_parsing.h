#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mixing/lacey.h"
#include "mixing/region.h"

namespace cli {

// Comma-separated numbers of an option value, e.g. "10,10,10"; throws drumix::Error naming
// `option` unless there are exactly `count` finite numbers.
std::vector<double> parse_numbers(const std::string& option, const std::string& text,
                                  std::size_t count);

// "nx,ny,nz" as positive integer cell counts.
std::array<int, 3> parse_cells(const std::string& option, const std::string& text);

// "ox,oy,oz,dx,dy,dz": an axis through a point along a direction.
mixing::Axis parse_axis(const std::string& text);

// "[NAME=]KIND:PARAMS" with KIND one of
//   shell:RMIN,RMAX     radial distance from the axis in [RMIN, RMAX] (m)
//   wall:DEPTH          within DEPTH (m) of the drum wall (largest r + radius of the bed)
//   slab:S0,S1          axial coordinate in [S0, S1] (m)
//   middle:FRACTION     the middle FRACTION of the bed's axial extent
//   box:X0,Y0,Z0,X1,Y1,Z1
// The name defaults to the spec itself.
mixing::Region parse_region(const std::string& text, const mixing::Axis& axis);

// Thread counts beyond this many times the machine's hardware threads are refused: they only
// slow a job down, and far beyond it the threads' stacks exhaust the memory (docs/limits.md).
inline constexpr unsigned kMaxThreadsPerHardwareThread = 4;

// A CLI11 check of a thread count: 0 (the default's marker) up to the limit above.
CLI::Validator thread_count();

}  // namespace cli
