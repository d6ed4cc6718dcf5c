#pragma once
// Runs spread over MPI ranks (`mpirun -n N cosim sweep ...`, `mpirun -n N cosim
// diagnose ...`): rank 0 runs the command; every other rank serves the executor's jobs
// (src/run/executor.hpp), one at a time, each as a worker process of its own binary on
// its own host, and sends back the job's exit code, output and wall time. The answer
// is the same as with local workers: the jobs are the same, each deterministic, and
// results are indexed by job whatever rank runs it.
//
// A launch is recognised by the launcher's environment (OpenMPI's OMPI_COMM_WORLD_SIZE,
// PMI_SIZE of MPICH / Hydra, PMIX_RANK); without one, or in a build without MPI, the
// world is this process alone and nothing here touches MPI. The jobs' own processes
// get an environment without those variables, so they are plain runs.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "src/run/executor.hpp"

namespace cosim::app::mpi {

// Call first in main. Under a launch with more than one rank it initialises MPI; on
// ranks >= 1 it serves jobs until rank 0 finishes and then exits the process (it
// returns only on rank 0). Registers the finalisation at exit.
void start(int argc, char** argv);

// 1 without a launch.
int world_size();
int rank();
// Whether this build can use MPI.
bool available();

// The jobs on ranks 1..N-1 (rank 0 only coordinates), as ProcessExecutor::run;
// `binary` is spawned on each worker's host. `stop` set: no new job is sent and the
// running ones are told to stop (their processes get SIGTERM).
std::vector<JobResult> run_on_ranks(const std::string& binary, const std::vector<Job>& jobs,
                                    const std::function<void(std::size_t, const JobResult&)>& on_done,
                                    const std::atomic<int>* stop);

// Whether `name=value` is one of the launcher's variables the jobs must not inherit.
bool is_launcher_variable(const char* entry);

}  // namespace cosim::app::mpi
