# Analytic physics cases of the engine (issue 3). Each asserts numbers against closed forms or
# the worked values of docs/contact-models.md, with its tolerance stated.
drumix_test(verification_tests
  SOURCES impact_test.cpp oblique_impact_test.cpp rolling_test.cpp conservation_test.cpp
          neighbour_oracle_test.cpp engine_state_test.cpp threaded_stepping_test.cpp
          lane_forces_test.cpp rotating_cylinder_test.cpp
  DEPENDS drumix_dem
  LABELS verification)
