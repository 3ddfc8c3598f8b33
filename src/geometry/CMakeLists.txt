drumix_module(geometry
  SOURCES motion.cpp aabb.cpp element.cpp distance_bound.cpp stl.cpp triangle_mesh.cpp
          surface_mesh.cpp
  DEPENDS drumix_core)
