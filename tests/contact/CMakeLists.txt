drumix_test(contact_test
  SOURCES materials_test.cpp normal_hooke_test.cpp normal_hertz_test.cpp kinematics_test.cpp
          tangential_test.cpp rolling_test.cpp rayleigh_time_test.cpp model_names_test.cpp
          lanes_test.cpp
          collision_test.cpp contact_energy_test.cpp cohesion_test.cpp
  DEPENDS drumix_contact)
