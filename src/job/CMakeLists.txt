drumix_module(job
  SOURCES scene_run.cpp csv_scene_output.cpp
  DEPENDS drumix_core drumix_dem drumix_study fmt::fmt)
