add_subdirectory(mixing)
add_subdirectory(cli)
add_subdirectory(contact)
