#include "mixing/species_map.h"

#include <algorithm>
#include <charconv>
#include <set>
#include <sstream>

#include "core/error.h"

namespace mixing {

SpeciesMap::SpeciesMap(std::map<int, int> type_to_species)
    : type_to_species_(std::move(type_to_species)) {}

namespace {
bool parse_int(const std::string& text, int& value) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}
}  // namespace

SpeciesMap SpeciesMap::parse(const std::string& text) {
  std::map<int, int> mapping;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const auto eq = item.find('=');
    int type = 0;
    int species = 0;
    if (eq == std::string::npos || !parse_int(item.substr(0, eq), type) ||
        !parse_int(item.substr(eq + 1), species)) {
      throw drumix::Error("--species",
                          "expected TYPE=SPECIES pairs such as 1=0,2=1, got '" + item + "'");
    }
    if (species != 0 && species != 1) {
      throw drumix::Error("--species", "species must be 0 or 1, got " + std::to_string(species) +
                                           " for type " + std::to_string(type));
    }
    if (!mapping.emplace(type, species).second) {
      throw drumix::Error("--species", "type " + std::to_string(type) + " is mapped twice");
    }
  }
  if (mapping.empty()) throw drumix::Error("--species", "the map is empty");
  return SpeciesMap(std::move(mapping));
}

SpeciesMap SpeciesMap::resolved_for(const std::vector<int>& types_present,
                                    const std::string& where) const {
  const std::set<int> types(types_present.begin(), types_present.end());
  if (is_explicit()) {
    for (int type : types) {
      if (!type_to_species_.count(type)) {
        throw drumix::Error(where, "type " + std::to_string(type) +
                                       " is not in the species map given with --species");
      }
    }
    return *this;
  }
  if (types.size() > 2) {
    std::string list;
    for (int type : types) list += (list.empty() ? "" : ", ") + std::to_string(type);
    throw drumix::Error(where, "the file has " + std::to_string(types.size()) +
                                   " particle types (" + list +
                                   "); map them to species 0 and 1 with --species");
  }
  std::map<int, int> mapping;
  int species = 0;
  for (int type : types) mapping[type] = species++;
  return SpeciesMap(std::move(mapping));
}

int SpeciesMap::species_of(int type) const {
  const auto it = type_to_species_.find(type);
  return it == type_to_species_.end() ? -1 : it->second;
}

}  // namespace mixing
