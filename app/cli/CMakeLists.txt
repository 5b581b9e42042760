# The command line: dispatch, and one file per command.
target_sources(koopinv_app PRIVATE
  cli.cpp
  command_line.cpp
  runs_command.cpp
  compare_command.cpp
  rig_commands.cpp
)
