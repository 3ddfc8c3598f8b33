drumix_module(core SOURCES error.cpp printable.cpp safe_file.cpp DEPENDS Eigen3::Eigen)
