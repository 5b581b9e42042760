# Study files: read, checked and resolved into core's Study; the built-in studies.
#   study_file     parseStudy and loadStudy: the top level, cases, sweeps, the resolved study
#   case_reader    the case fields, section by section, and the plant's assumptions
#   json_reader    values read at their JSON path, every rejection naming it
#   study_writer   the explicit form of each section (the resolved study)
#   case_merge     how a case or a sweep point overrides the study
#   sweep          sweep axes and points, the choice of stored series
#   report_section the optional "report" member: captions, a claim, a note
target_sources(koopinv_app PRIVATE
  study_file.cpp
  case_reader.cpp
  json_reader.cpp
  study_writer.cpp
  case_merge.cpp
  sweep.cpp
  report_section.cpp
  builtin_studies.cpp
)
