# Benchmarks (Google Benchmark): `make bench`. They load the built-in studies through the app
# library, so they time exactly what `koopinv run paper` computes.
find_package(benchmark REQUIRED)
add_executable(koopinv-bench bench_identification.cpp bench_parallel.cpp bench_simulation.cpp bench_nest.cpp)
target_link_libraries(koopinv-bench PRIVATE koopinv_app benchmark::benchmark)
# The memory of single cases against their estimate (bench/memory.sh runs a set): a measurement.
add_executable(koopinv-bench-memory bench_memory.cpp)
target_link_libraries(koopinv-bench-memory PRIVATE koopinv_app)
# How the cost of one case grows with the horizon, N, M and the plant's order, on 1 and 2 threads
# (bench/growth-table.py turns its JSON into the tables of docs/performance.md): a measurement.
add_executable(koopinv-bench-growth bench_growth.cpp)
target_link_libraries(koopinv-bench-growth PRIVATE koopinv_app benchmark::benchmark)
