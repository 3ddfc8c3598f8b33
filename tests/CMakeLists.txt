add_subdirectory(mixing)
add_subdirectory(cli)
