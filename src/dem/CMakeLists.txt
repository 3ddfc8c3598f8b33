drumix_module(dem SOURCES cell_grid.cpp contact_tables.cpp engine.cpp particles.cpp DEPENDS
                  drumix_core drumix_contact drumix_geometry)
