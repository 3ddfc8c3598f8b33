drumix_test(dem_tests SOURCES engine_test.cpp mesh_wall_test.cpp pair_list_test.cpp
                          wall_candidates_test.cpp history_carry_test.cpp DEPENDS drumix_dem)
