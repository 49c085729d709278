# The master-curve fit (docs/physics.md, "Master curve"): Vogel–Peukert model, equivalent velocity, GSL least squares.
# pipelines/plot_master_curve.gp is embedded into the library so that --plot needs no installed
# script; editing it reconfigures.
set(plot_script ${PROJECT_SOURCE_DIR}/pipelines/plot_master_curve.gp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${plot_script})
file(READ ${plot_script} DEMBREAK_PLOT_SCRIPT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/fit/plot_script.hpp
     CONTENT "#pragma once\n// Generated from pipelines/plot_master_curve.gp by lib/fit/CMakeLists.txt.\nnamespace dembreak::fit {\ninline constexpr const char* kPlotMasterCurveScript = R\"gnuplot(@DEMBREAK_PLOT_SCRIPT@)gnuplot\";\n}\n"
     @ONLY)
dembreak_component(fit
  SOURCES least_squares.cpp vogel_peukert.cpp master_curve.cpp psd_cases.cpp master_curve_json.cpp plot.cpp
          run_fit_master_curve.cpp
  DEPS dembreak::core dembreak::io GSL::gsl)
target_include_directories(dembreak_fit PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
