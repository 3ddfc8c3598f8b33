// The study the executor tests run with fake job runners: two jobs (10 and 20 rpm) of 1 s sampled
// every 0.5 s, 3 sample times each, never simulated.
#pragma once

namespace sched::fakes {

inline constexpr const char* kFakeStudy = R"({
  "kind": "study", "name": "fake",
  "base_job": {"kind": "drum", "drum": {"diameter": 0.1, "width": 0.03},
               "bed": {"diameters": [0.006, 0.006]},
               "rotation": {"rpm": 10, "duration": 1}, "sampling": {"every": 0.5}},
  "design": [{"factors": {"rotation.rpm": [10, 20]}}]
})";

}  // namespace sched::fakes
