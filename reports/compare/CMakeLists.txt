# Figure regression: figure files, pixel and sidecar comparison, the summary page.
target_sources(koopinv_reports PRIVATE
  figure_compare.cpp
)
