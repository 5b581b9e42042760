# Benchmarks (Google Benchmark): `make bench`.
find_package(benchmark REQUIRED)
add_executable(koopinv-bench bench_identification.cpp)
target_link_libraries(koopinv-bench PRIVATE koopinv_core benchmark::benchmark)
