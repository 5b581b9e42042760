# Reports of stored runs: the runs read back from the database into reports' model, rendered by
# the drawing module, loaded on first use.
target_sources(koopinv_app PRIVATE
  report_builder.cpp
  report_folder.cpp
  render_module_loader.cpp
)
