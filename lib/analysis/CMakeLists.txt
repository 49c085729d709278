# Fragment analysis (docs/physics.md, "Analysis"; paper §4.2–4.3, Eqs 17–18).
dembreak_component(analysis
  SOURCES fragments.cpp damage.cpp ellipsoid.cpp size_distribution.cpp analysis_files.cpp
          run_label_fragments.cpp run_fit_ellipsoid.cpp run_size_distribution.cpp strength.cpp
  DEPS dembreak::core dembreak::io Boost::graph)
