drumix_module(geometry
  SOURCES motion.cpp aabb.cpp element.cpp stl.cpp triangle_mesh.cpp
  DEPENDS drumix_core)
