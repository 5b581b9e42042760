# The run database: SQLite through a checked RAII layer.
target_sources(koopinv_app PRIVATE
  sqlite.cpp
  run_database.cpp
  run_database_schema.cpp
  stored_run.cpp
  shard_merge.cpp
)
