drumix_module(contact
  SOURCES materials.cpp pair_material.cpp normal_hooke.cpp rayleigh_time.cpp
          model_names.cpp
  DEPENDS drumix_core)
