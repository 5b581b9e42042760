# Reports of stored runs: the runs read back from the database into reports' model, rendered.
target_sources(koopinv_app PRIVATE
  report_builder.cpp
)
