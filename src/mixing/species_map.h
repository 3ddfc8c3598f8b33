#pragma once

#include <map>
#include <string>
#include <vector>

namespace mixing {

// Which particle type numbers (of a CSV file or a LIGGGHTS/LAMMPS dump) make species 0 and 1.
//
// Explicit: every type present must be listed, e.g. {1: 0, 2: 1, 3: 1}. Default (empty map): the
// lowest type present becomes species 0 and the next species 1; a file with more than two types
// then needs an explicit map.
class SpeciesMap {
 public:
  SpeciesMap() = default;
  explicit SpeciesMap(std::map<int, int> type_to_species);

  // Parses "1=0,2=1,3=1". Throws drumix::Error naming the option on bad syntax or species not 0/1.
  static SpeciesMap parse(const std::string& text);

  bool is_explicit() const { return !type_to_species_.empty(); }

  // Resolves the default rule against the types present in a file. Throws drumix::Error with
  // `where` when a type is unmapped or the default rule meets more than two types.
  SpeciesMap resolved_for(const std::vector<int>& types_present, const std::string& where) const;

  // Species of `type` in a resolved map; -1 when unmapped.
  int species_of(int type) const;

 private:
  std::map<int, int> type_to_species_;
};

}  // namespace mixing
