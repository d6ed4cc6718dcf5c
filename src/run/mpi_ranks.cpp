#include "src/run/mpi_ranks.hpp"

#include <cstdlib>
#include <cstring>

#ifdef COSIM_WITH_MPI
#include <mpi.h>

#include <chrono>
#include <thread>
#endif

#include "src/common/error.hpp"

namespace cosim::app::mpi {

namespace {

int g_size = 1, g_rank = 0;

// The launchers' environment: OpenMPI (OMPI_COMM_WORLD_*), PMIx, MPICH / Hydra (PMI_*).
const char* const kLauncherPrefixes[] = {"OMPI_", "PMIX_", "PMI_", "HYDRA_", "MPI_LOCALNRANKS", "MPI_LOCALRANKID"};

bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (const char* s = std::getenv(v); s && *s) return true;
  return false;
}

#ifdef COSIM_WITH_MPI
enum Tag : int { kJob = 1, kResult = 2, kCancel = 3, kDone = 4 };

// A job or a result as one buffer: each field as its length, a colon, and its bytes.
std::string pack(const std::vector<std::string>& fields) {
  std::string out;
  for (const std::string& f : fields) {
    out += std::to_string(f.size());
    out += ':';
    out += f;
  }
  return out;
}

std::vector<std::string> unpack(const std::string& text) {
  std::vector<std::string> fields;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t colon = text.find(':', at);
    const std::size_t n = std::stoul(text.substr(at, colon - at));
    fields.push_back(text.substr(colon + 1, n));
    at = colon + 1 + n;
  }
  return fields;
}

void send(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive(int from, int tag, MPI_Status* status_out = nullptr) {
  MPI_Status status;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
  int n = 0;
  MPI_Get_count(&status, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (status_out) *status_out = status;
  return text;
}

// Ranks >= 1: run what rank 0 sends, one job at a time, until it says done.
[[noreturn]] void serve() {
  for (;;) {
    MPI_Status status;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
    if (status.MPI_TAG == kDone) {
      (void)receive(0, kDone);
      MPI_Finalize();
      std::_Exit(0);
    }
    if (status.MPI_TAG == kCancel) {  // a cancel that arrived after its job ended
      (void)receive(0, kCancel);
      continue;
    }
    std::vector<std::string> fields = unpack(receive(0, kJob));
    const std::string index = fields.at(0), binary = fields.at(1);
    Job job;
    job.args.assign(fields.begin() + 2, fields.end());
    // The job's process is watched here; a cancel from rank 0 stops it (SIGTERM).
    std::atomic<int> cancel{0};
    const ProcessExecutor local(1, binary);
    const std::vector<JobResult> r = local.run({job}, {}, &cancel, [&cancel] {
      int flag = 0;
      MPI_Iprobe(0, kCancel, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
      if (flag) {
        (void)receive(0, kCancel);
        cancel = 1;
      }
    });
    const JobResult& result = r.front();
    send(pack({index, result.started ? "1" : "0", std::to_string(result.exit_code), std::to_string(result.wall_s),
               result.out, result.err}),
         0, kResult);
  }
}

void finish_at_exit() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized || g_rank != 0) return;
  for (int r = 1; r < g_size; ++r) send("", r, kDone);
  MPI_Finalize();
}
#endif

}  // namespace

bool is_launcher_variable(const char* entry) {
  for (const char* prefix : kLauncherPrefixes)
    if (std::strncmp(entry, prefix, std::strlen(prefix)) == 0) return true;
  return false;
}

bool available() {
#ifdef COSIM_WITH_MPI
  return true;
#else
  return false;
#endif
}

void start(int argc, char** argv) {
  if (!launched()) return;
#ifdef COSIM_WITH_MPI
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  if (g_rank != 0) serve();
  std::atexit(finish_at_exit);
#else
  (void)argc;
  (void)argv;
#endif
}

int world_size() { return g_size; }
int rank() { return g_rank; }

std::vector<JobResult> run_on_ranks(const std::string& binary, const std::vector<Job>& jobs,
                                    const std::function<void(std::size_t, const JobResult&)>& on_done,
                                    const std::atomic<int>* stop) {
  std::vector<JobResult> results(jobs.size());
#ifdef COSIM_WITH_MPI
  std::vector<long> busy(static_cast<std::size_t>(g_size), -1);  // rank -> job
  std::size_t next = 0, running = 0;
  bool stopping = false;
  while (next < jobs.size() || running > 0) {
    if (!stopping && stop && stop->load() != 0) {
      stopping = true;
      for (int r = 1; r < g_size; ++r)
        if (busy[static_cast<std::size_t>(r)] >= 0) send("", r, kCancel);
      next = jobs.size();  // the rest stay not started
    }
    for (int r = 1; r < g_size && next < jobs.size(); ++r) {
      if (busy[static_cast<std::size_t>(r)] >= 0) continue;
      std::vector<std::string> fields{std::to_string(next), binary};
      fields.insert(fields.end(), jobs[next].args.begin(), jobs[next].args.end());
      send(pack(fields), r, kJob);
      busy[static_cast<std::size_t>(r)] = static_cast<long>(next);
      ++next;
      ++running;
    }
    if (running == 0) break;
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {  // poll, so that a stop is seen within 20 ms
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const std::vector<std::string> f = unpack(receive(status.MPI_SOURCE, kResult));
    const std::size_t index = std::stoul(f.at(0));
    JobResult& r = results[index];
    r.started = f.at(1) == "1";
    r.exit_code = std::stoi(f.at(2));
    r.wall_s = std::stod(f.at(3));
    r.out = f.at(4);
    r.err = f.at(5);
    busy[static_cast<std::size_t>(status.MPI_SOURCE)] = -1;
    --running;
    if (on_done) on_done(index, r);
  }
#else
  (void)binary;
  (void)jobs;
  (void)on_done;
  (void)stop;
  throw Error({}, "this cosim was built without MPI");
#endif
  return results;
}

}  // namespace cosim::app::mpi
