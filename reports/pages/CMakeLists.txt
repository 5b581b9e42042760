# The text pages of report.pdf, as HTML (pages.h): each run's pages, the results, and the
# pages of the studies beyond the paper's.
target_sources(koopinv_reports PRIVATE
  html.cpp
  run_pages.cpp
  results_page.cpp
  beyond_pages.cpp
)
