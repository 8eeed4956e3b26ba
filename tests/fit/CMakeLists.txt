# tests of `mcdem fit` (io/fit/): the search against closed forms, the command on a small scene
mcdem_add_test_suite(fit_tests
  first_loading_scene_test.cpp
  fit_command_test.cpp
  levenberg_marquardt_test.cpp)
target_link_libraries(fit_tests PRIVATE mcdem_io_fit)
add_dependencies(fit_tests mcdem)
target_compile_definitions(fit_tests PRIVATE MCDEM_EXECUTABLE="$<TARGET_FILE:mcdem>"
                                             MCDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The figure, drawn headless from a small fit_curve.csv; and the status it ends with when
# python3 cannot import matplotlib.
add_test(NAME fit_figure
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_fit_test.py
                 ${PROJECT_SOURCE_DIR}/tools/plot_fit.py)
set_tests_properties(fit_figure PROPERTIES LABELS fit_tests ENVIRONMENT MPLBACKEND=Agg)
