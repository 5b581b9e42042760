# Figure regression, one file a job: figure files, pixel and sidecar comparison, the comparison
# of two figures, the pairing of REF and NEW, the text and JSON printed, the output folder and
# its summary page, the --update plan.
target_sources(koopinv_reports PRIVATE
  figure_file.cpp
  pixel_comparison.cpp
  sidecar_comparison.cpp
  figure_comparison.cpp
  directory_comparison.cpp
  comparison_text.cpp
  comparison_folder.cpp
  summary_page.cpp
  update_plan.cpp
)
