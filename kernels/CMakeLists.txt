# Header-only execution layer and kernels. They depend on oneTBB only (through the
# C++ parallel algorithms of libstdc++), never on Eigen, HDF5, TOML or I/O.
add_library(hydrofrac_exec INTERFACE)
add_library(hydrofrac::exec ALIAS hydrofrac_exec)
set_target_properties(hydrofrac_exec PROPERTIES EXPORT_NAME exec)
target_include_directories(hydrofrac_exec INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(hydrofrac_exec INTERFACE cxx_std_20)
target_link_libraries(hydrofrac_exec INTERFACE TBB::tbb)
# The kernels' loops vectorise only with these flags, and no result changes with them:
# -fopenmp-simd honours `#pragma omp simd` (lockstep line sweeps) and enables no OpenMP
# runtime; -fno-math-errno lets sqrt be a vector instruction; -fno-trapping-math lets GCC
# if-convert the selects of a spring's force (broken bonds, zero length) and of the walls,
# which it otherwise moves into branches it will not vectorise (the stencil force pass was
# scalar without it). Neither reassociates or contracts arithmetic: the bits stay the same.
# -ffp-contract=off keeps a * b + c two roundings. GCC's default for C++ (`fast`) fuses them
# into an FMA wherever the target has one (-march=native), and whether it does depends on how
# each call site was inlined: the same per-row code inlined into the one-thread loop and into
# the TBB body gave different last bits (20 December). Costs nothing measurable on the
# memory-bound kernels, up to 3-10 % on a cg iteration (back to back).
target_compile_options(hydrofrac_exec INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd -fno-math-errno -fno-trapping-math -ffp-contract=off>)

add_library(hydrofrac_kernels INTERFACE)
add_library(hydrofrac::kernels ALIAS hydrofrac_kernels)
set_target_properties(hydrofrac_kernels PROPERTIES EXPORT_NAME kernels)
target_link_libraries(hydrofrac_kernels INTERFACE hydrofrac_exec)
