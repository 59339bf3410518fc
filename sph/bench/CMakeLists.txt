# wavestrike-sph-bench: particle-steps per second, mean neighbour count and memory per particle of
# the SPH step on dam-break scenes of a given size. Run the matrix with scripts/bench_sph.sh.
add_executable(wavestrike-sph-bench sph_bench.cpp)
target_link_libraries(wavestrike-sph-bench PRIVATE wavestrike::sph CLI11::CLI11 wavestrike::build_flags)
