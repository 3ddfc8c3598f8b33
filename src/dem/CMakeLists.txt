drumix_module(dem
  SOURCES block_schedule.cpp cell_grid.cpp contact_tables.cpp drum.cpp engine.cpp insertion.cpp
          integration_lanes.cpp pair_list.cpp particles.cpp wall_candidates.cpp wall_elements.cpp
  DEPENDS drumix_core drumix_contact drumix_geometry)
if(OpenMP_CXX_FOUND)
  target_link_libraries(drumix_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
