drumix_module(mixing
  SOURCES region.cpp nearest_neighbour.cpp bed_surface.cpp lacey.cpp particle_file.cpp species_map.cpp
  DEPENDS drumix_core nanoflann::nanoflann)
