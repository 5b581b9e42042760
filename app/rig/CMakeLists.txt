# The file formats of the real-plant commands: plans, measured outputs, trajectories (CSV).
target_sources(koopinv_app PRIVATE
  csv_table.cpp
)
