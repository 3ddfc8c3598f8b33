drumix_test(plot_test SOURCES section_picture_test.cpp DEPENDS drumix_plot)
