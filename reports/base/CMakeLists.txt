# What every part of a report builds on:
#   report_model.h  the runs of a report as they were stored (header only)
#   figure_views    what the figures and pages show of the runs, in one place
#   style           the one style sheet: palette, fonts, sizes, the colour map
#   figure_export   PNG and PDF files of a figure, with deterministic bytes
#   sidecar         the data file beside each figure: written and read here
target_sources(koopinv_reports PRIVATE
  figure_views.cpp
  style.cpp
  figure_export.cpp
  sidecar.cpp
)
