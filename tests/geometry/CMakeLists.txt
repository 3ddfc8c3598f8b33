drumix_test(geometry_tests
  SOURCES motion_test.cpp aabb_test.cpp primitives_test.cpp element_test.cpp stl_test.cpp
          triangle_mesh_test.cpp distance_bound_test.cpp surface_mesh_test.cpp
  DEPENDS drumix_geometry)
