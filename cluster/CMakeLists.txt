# The MPI job (mpirun, srun): linked by the quadtune executable alone, so the libraries, the
# installed package and the Python module never need MPI.
add_library(quadtune_cluster flight_wire.cc mpi_job.cc)
target_link_libraries(quadtune_cluster PUBLIC quadtune_tuner quadtune_sim MPI::MPI_CXX fmt::fmt)
