# Study files: read, checked and resolved into core's Study; the built-in studies.
target_sources(koopinv_app PRIVATE
  study_file.cpp
  builtin_studies.cpp
)
