drumix_module(core SOURCES error.cpp printable.cpp safe_file.cpp shortest_decimal.cpp DEPENDS Eigen3::Eigen)
