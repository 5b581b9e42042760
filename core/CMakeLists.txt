# core: the mathematics. Links Eigen and the standard library's threads only, so a stray Qt or SQLite
# include fails to compile.
add_library(koopinv_core STATIC
  plant.cpp
  reference.cpp
  random_stream.cpp
  simulation.cpp
  koopman_operator.cpp
  identification.cpp
  operator_fit.cpp
  tracking.cpp
  study.cpp
  model_inverse.cpp
  regularisation.cpp
  differentiator.cpp
  work_pool.cpp
  cost.cpp
  diagnostics.cpp
)
target_include_directories(koopinv_core PUBLIC ${CMAKE_SOURCE_DIR})
# The work pool uses std::thread: Threads::Threads is the standard library's own.
find_package(Threads REQUIRED)
target_link_libraries(koopinv_core PUBLIC Eigen3::Eigen Threads::Threads)
# Linked into the drawing module too (reports/render_module.h). The libraries that link Qt are
# position-independent through Qt's own targets.
set_target_properties(koopinv_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The numbers must be the same bytes on every x86-64 machine and on every instruction-set path
# of the simulation's step loop (simulation.h): a multiplication and an addition are never fused
# into one rounding, whatever instructions the compiler may use.
target_compile_options(koopinv_core PRIVATE -ffp-contract=off)
