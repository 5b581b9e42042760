# Running studies: the thread pool, and the text and JSON forms of computed runs.
target_sources(koopinv_app PRIVATE
  run_executor.cpp
  run_output.cpp
)
