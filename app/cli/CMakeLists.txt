# The command line: dispatch (cli), what every command shares (command_line), and one file per
# command (commands.h lists them).
target_sources(koopinv_app PRIVATE
  cli.cpp
  command_line.cpp
  run_command.cpp
  report_command.cpp
  studies_command.cpp
  runs_command.cpp
  db_command.cpp
  compare_command.cpp
  design_command.cpp
  simulate_rig_command.cpp
  identify_command.cpp
  feedforward_command.cpp
  plot_command.cpp
  rig_options.cpp
)
