drumix_module(core SOURCES error.cpp DEPENDS Eigen3::Eigen)
