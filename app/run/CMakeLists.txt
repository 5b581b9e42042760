# Running studies: the thread pool, the text and JSON forms of runs, reports of stored runs.
target_sources(koopinv_app PRIVATE
  run_executor.cpp
  run_output.cpp
  report_builder.cpp
)
