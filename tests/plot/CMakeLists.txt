drumix_test(plot_test SOURCES section_picture_test.cpp plot_figure_test.cpp DEPENDS drumix_plot)
