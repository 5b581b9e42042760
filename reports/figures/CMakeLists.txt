# One function per figure (figures.h), and the plot pieces they share (plot_helpers.h).
target_sources(koopinv_reports PRIVATE
  plot_helpers.cpp
  time_figures.cpp
  identification_figures.cpp
  sweep_figures.cpp
)
