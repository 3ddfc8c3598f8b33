# One static library per folder; each links only what docs/architecture.md allows, so a
# forbidden #include fails to build (include paths come only through target_link_libraries).
add_subdirectory(core)
add_subdirectory(mixing)
add_subdirectory(cli)
add_subdirectory(contact)
add_subdirectory(geometry)
add_subdirectory(dem)
add_subdirectory(study)
add_subdirectory(store)
add_subdirectory(plot)
add_subdirectory(job)
add_subdirectory(sched)
add_subdirectory(report)
