# The file formats of the real-plant commands (docs/real-plant.md):
#   csv_table     strict numeric CSV, read with file:line messages and written losslessly
#   plan          the experiment plan on disk: manifest.json, experiment-NN.csv, PLAN.txt
#   measurements  what the rig recorded, read at the plan's grid times
#   trajectory    a desired trajectory from a CSV file, with or without its derivatives
target_sources(koopinv_app PRIVATE
  csv_table.cpp
  plan.cpp
  measurements.cpp
  trajectory.cpp
)
