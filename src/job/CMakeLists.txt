drumix_module(job
  SOURCES scene_job.cpp scene_run.cpp csv_scene_output.cpp drum_scene.cpp bed_filler.cpp lattice_filler.cpp poured_filler.cpp fill_measure.cpp packing_calibration.cpp bed_sample.cpp bed_overlap.cpp drum_run.cpp drum_job_output.cpp
  DEPENDS drumix_core drumix_dem drumix_mixing drumix_study drumix_store drumix_plot fmt::fmt)
