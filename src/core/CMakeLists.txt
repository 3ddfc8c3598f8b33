drumix_module(core SOURCES error.cpp printable.cpp DEPENDS Eigen3::Eigen)
