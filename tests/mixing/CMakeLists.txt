drumix_test(mixing_tests
  SOURCES nearest_neighbour_test.cpp lacey_test.cpp region_test.cpp particle_file_test.cpp
          species_map_test.cpp bed_surface_test.cpp repose_snapshot_test.cpp
  DEPENDS drumix_mixing)
