# Pictures through gnuplot (Debian's gnuplot-nox): the job's cross-section slices and the report's
# plots. Core only.
drumix_module(plot
  SOURCES gnuplot.cpp section_picture.cpp
  DEPENDS drumix_core fmt::fmt)
