# Running studies: the thread pool, and the text and JSON forms of computed runs.
target_sources(koopinv_app PRIVATE
  interruption.cpp
  run_costs.cpp
  run_executor.cpp
  run_output.cpp
)
