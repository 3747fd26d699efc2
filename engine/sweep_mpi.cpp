#include "engine/sweep_mpi.h"

#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <ostream>
#include <thread>

#include "engine/interrupt.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kTagResult = 1;  // worker -> rank 0: a finished row ("" on the first request)
constexpr int kTagCase = 2;    // rank 0 -> worker: the next case index, -1 for "stop"
constexpr char kSep = '\x1f';  // field separator of an encoded row

std::string encode(const SweepRow& r) {
  auto num = [](double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
  };
  std::string s = std::to_string(r.index) + kSep + (r.completed ? "1" : "0") + kSep +
                  num(r.wall_s) + kSep + r.message + kSep + r.worker;
  for (const std::optional<double>& v : r.results) s += kSep + (v ? num(*v) : std::string());
  return s;
}

SweepRow decode(const std::string& s) {
  std::vector<std::string> f;
  std::size_t a = 0;
  for (std::size_t b; (b = s.find(kSep, a)) != std::string::npos; a = b + 1) {
    f.push_back(s.substr(a, b - a));
  }
  f.push_back(s.substr(a));
  SweepRow r;
  r.results.assign(sweep_result_columns().size(), std::nullopt);
  if (f.size() != 5 + r.results.size()) {
    r.index = -1;
    return r;
  }
  r.index = std::stoi(f[0]);
  r.completed = f[1] == "1";
  r.wall_s = std::strtod(f[2].c_str(), nullptr);
  r.message = f[3];
  r.worker = f[4];
  for (std::size_t k = 0; k < r.results.size(); ++k) {
    if (!f[5 + k].empty()) r.results[k] = std::strtod(f[5 + k].c_str(), nullptr);
  }
  return r;
}

std::string worker_name() {
  int rank = 0, len = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  char host[MPI_MAX_PROCESSOR_NAME];
  MPI_Get_processor_name(host, &len);
  return "rank " + std::to_string(rank) + " on " + std::string(host, static_cast<std::size_t>(len));
}

// Ranks > 0: ask for a case, run it, send its row with the next request.
void worker_loop(const SweepPlan& plan, int threads) {
  const std::string me = worker_name();
  std::string msg;
  for (;;) {
    MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
    int index = -1;
    MPI_Recv(&index, 1, MPI_INT, 0, kTagCase, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) return;
    msg = encode(run_planned_case_or_fail(plan, index, threads, me));
  }
}

// Rank 0: hands out cases until every other rank has been told to stop, while its own
// worker thread (when MPI allows threads) takes cases from the same queue.
void dispatcher_loop(SweepPlan& plan, int ranks, bool own_worker, int threads,
                     SweepProgress& progress) {
  const int n = static_cast<int>(plan.spec.cases.size());
  std::mutex m;
  std::size_t next = 0;
  auto take = [&]() {
    const std::lock_guard<std::mutex> lock(m);
    // After Ctrl-C (rank 0's SIGINT handler) every request gets "stop".
    if (interrupt_requested()) return -1;
    return next < plan.todo.size() ? plan.todo[next++] : -1;
  };
  auto store = [&](SweepRow row) {
    const std::lock_guard<std::mutex> lock(m);
    if (row.index < 0 || row.index >= n) return;
    progress.case_done(row, sweep_case_dir_name(row.index, n));
    plan.rows[static_cast<std::size_t>(row.index)] = std::move(row);
  };
  std::thread local;
  const std::string me = worker_name();  // MPI calls stay on this thread
  if (own_worker) {
    local = std::thread([&]() {
      for (int i = take(); i >= 0; i = take())
        store(run_planned_case_or_fail(plan, i, threads, me));
    });
  }
  int active = ranks - 1;
  std::string buf;
  while (active > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    if (flag == 0) {
      // Polling with a short sleep instead of a blocking receive, which would spin a core
      // that the local worker needs.
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    int len = 0;
    MPI_Get_count(&st, MPI_CHAR, &len);
    buf.assign(static_cast<std::size_t>(len), '\0');
    MPI_Recv(buf.data(), len, MPI_CHAR, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (len > 0) store(decode(buf));
    int index = take();
    MPI_Send(&index, 1, MPI_INT, st.MPI_SOURCE, kTagCase, MPI_COMM_WORLD);
    if (index < 0) --active;
  }
  if (local.joinable()) local.join();
}

}  // namespace

bool sweep_mpi_launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

int run_sweep_mpi(const SweepOptions& opt, std::ostream& out, std::ostream& err) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  // Ranks on the same node share its cores.
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
  int node_ranks = 1;
  MPI_Comm_size(node, &node_ranks);
  MPI_Comm_free(&node);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads =
      opt.threads > 0 ? opt.threads
                      : std::max(1, std::min(omp_get_num_procs(), hw / std::max(1, node_ranks)));

  int status = 0;
  SweepPlan plan;
  if (rank == 0) {
    try {
      if (opt.jobs != 1) {
        throw ScenarioError("--jobs " + std::to_string(opt.jobs) +
                            ": under MPI every rank runs one case at a time; start more ranks");
      }
      plan = plan_sweep(opt);
    } catch (const std::exception& e) {
      err << "beamtire: error: " << e.what() << "\n";
      status = 2;
    }
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (status != 0) {
    MPI_Finalize();
    return status;
  }
  const auto t0 = Clock::now();
  if (rank == 0) {
    const bool own_worker = provided >= MPI_THREAD_FUNNELED || ranks == 1;
    const int workers = std::max(1, ranks - (own_worker ? 0 : 1));
    SweepProgress progress(opt.progress, static_cast<int>(plan.todo.size()), workers, threads);
    dispatcher_loop(plan, ranks, own_worker, threads, progress);
    progress.finish();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    try {
      status = finish_sweep(plan, wall, workers, threads, out, err);
    } catch (const std::exception& e) {
      err << "beamtire: error: " << e.what() << "\n";
      status = 1;
    }
  } else {
    // The same sweep file and base as rank 0 (which checked them): read, not re-checked.
    try {
      plan.spec = read_sweep_file(opt.sweep_file);
      plan.spec.max_memory_gb = opt.max_memory_gb;
      plan.base = std::make_unique<ScenarioDocument>(sweep_base_document(plan.spec, opt.sets));
      plan.out_dir = opt.out_dir;
    } catch (const std::exception& e) {
      err << "beamtire: error on rank " << rank << ": " << e.what() << "\n";
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
    worker_loop(plan, threads);
  }
  MPI_Finalize();
  return status;
}

}  // namespace bt::engine
