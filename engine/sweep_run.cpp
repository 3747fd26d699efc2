#include "engine/sweep_run.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <ostream>
#include <thread>

#include "engine/interrupt.h"
#include "engine/outputs.h"
#include "engine/size_checks.h"

namespace bt::engine {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string case_dir(const SweepPlan& plan, int index) {
  return (fs::path(plan.out_dir) /
          sweep_case_dir_name(index, static_cast<int>(plan.spec.cases.size())))
      .string();
}

}  // namespace

int sweep_threads_per_case(int workers, int requested) {
  if (requested > 0) return requested;
  return std::max(1, omp_get_num_procs() / std::max(1, workers));
}

SweepPlan plan_sweep(const SweepOptions& opt) {
  SweepPlan plan;
  plan.out_dir = opt.out_dir;
  // The --jobs cases that run at once share the limit.
  terrain::MemoryBudget budget = run_memory_budget(opt.max_memory_gb, 0.0, "").divided(opt.jobs);
  budget.hint = "raise with --max-memory-gb";  // the base's [scenario] applies to each run
  plan.spec = read_sweep_file(opt.sweep_file, budget);
  plan.spec.max_memory_gb = opt.max_memory_gb;
  plan.spec.memory_share = std::max(1, opt.jobs);
  plan.base = std::make_unique<ScenarioDocument>(sweep_base_document(plan.spec, opt.sets));
  check_sweep_cases(*plan.base, plan.spec);

  const int n = static_cast<int>(plan.spec.cases.size());
  plan.rows.assign(static_cast<std::size_t>(n), std::nullopt);
  const fs::path dir(opt.out_dir);
  if (!opt.resume && fs::exists(dir)) {
    // Never mix two sweeps in one folder by accident.
    bool earlier = fs::exists(dir / "sweep.csv");
    if (fs::is_directory(dir)) {
      for (const auto& e : fs::directory_iterator(dir)) {
        earlier =
            earlier || (e.is_directory() && e.path().filename().string().rfind("case_", 0) == 0);
      }
    }
    if (earlier) {
      throw ScenarioError(opt.out_dir +
                          ": holds an earlier sweep; continue it with --resume or sweep into a "
                          "new --out directory");
    }
  }
  for (int i = 0; i < n; ++i) {
    const SweepCase& c = plan.spec.cases[static_cast<std::size_t>(i)];
    if (opt.resume && sweep_case_completed(*plan.base, plan.spec, c, case_dir(plan, i))) {
      plan.rows[static_cast<std::size_t>(i)] = read_sweep_row(i, case_dir(plan, i));
      plan.rows[static_cast<std::size_t>(i)]->worker = "earlier";
      ++plan.resumed;
    } else {
      plan.todo.push_back(i);
    }
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw ScenarioError(opt.out_dir + ": cannot create the output directory" +
                        (ec ? ": " + ec.message() : std::string()));
  }
  return plan;
}

SweepRow run_planned_case(const SweepPlan& plan, int index, int threads) {
  return run_sweep_case(*plan.base, plan.spec, plan.spec.cases.at(static_cast<std::size_t>(index)),
                        case_dir(plan, index), threads);
}

SweepRow run_planned_case_or_fail(const SweepPlan& plan, int index, int threads,
                                  const std::string& worker) {
  SweepRow row;
  try {
    row = run_planned_case(plan, index, threads);
  } catch (const std::exception& e) {
    row.index = index;
    row.message = e.what();
    row.results.assign(sweep_result_columns().size(), std::nullopt);
  }
  row.worker = worker;
  return row;
}

SweepProgress::SweepProgress(bool bar, int total, int workers, int threads)
    : bar_(bar), total_(total), start_(Clock::now()) {
  std::fprintf(stderr, "beamtire sweep: %d case%s to run, %d at once, %d thread%s each\n", total,
               total == 1 ? "" : "s", workers, threads, threads == 1 ? "" : "s");
  if (bar_) draw();
}

void SweepProgress::draw() {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double left =
      done_ > 0 ? elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_) : 0.0;
  constexpr int width = 30;
  char bar[width + 1];
  const int full = total_ > 0 ? done_ * width / total_ : width;
  for (int k = 0; k < width; ++k) bar[k] = k < full ? '#' : '.';
  bar[width] = '\0';
  std::fprintf(stderr, "\r[%s] %d/%d cases  %d failed  %.0f s elapsed  %.0f s left\033[K", bar,
               done_, total_, failed_, elapsed, left);
  std::fflush(stderr);
}

void SweepProgress::case_done(const SweepRow& row, const std::string& dir_name) {
  ++done_;
  failed_ += row.completed ? 0 : 1;
  if (bar_) {
    draw();
  } else {
    std::fprintf(stderr, "[%d/%d] %s %s in %.3g s%s%s\n", done_, total_, dir_name.c_str(),
                 row.completed ? "completed" : "failed", row.wall_s, row.completed ? "" : ": ",
                 row.message.c_str());
    std::fflush(stderr);
  }
}

void SweepProgress::finish() {
  if (bar_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
}

namespace {
// Case i's row, or a failed row saying `message` where none came back.
SweepRow row_or_failed(const SweepPlan& plan, int i, const char* message) {
  const std::optional<SweepRow>& row = plan.rows[static_cast<std::size_t>(i)];
  if (row) return *row;
  SweepRow r;
  r.index = i;
  r.message = message;
  r.results.assign(sweep_result_columns().size(), std::nullopt);
  return r;
}
}  // namespace

int finish_interrupted_sweep(const SweepPlan& plan, std::ostream& err) {
  const int n = static_cast<int>(plan.spec.cases.size());
  // The rows so far as sweep.csv.partial (an incomplete sweep has no sweep.csv).
  PartialFile f((fs::path(plan.out_dir) / "sweep.csv").string());
  f.write(sweep_csv_header(plan.spec) + "\n");
  int completed = 0;
  for (int i = 0; i < n; ++i) {
    const SweepRow r = row_or_failed(plan, i, "not run (interrupted)");
    completed += r.completed ? 1 : 0;
    f.write(sweep_csv_line(plan.spec, r) + "\n");
  }
  err << "beamtire sweep: interrupted: " << completed << " of " << n << " cases complete";
  if (plan.resumed > 0) err << " (" << plan.resumed << " of them from earlier)";
  err << "; rows so far in " << f.path() << ".partial\n"
      << "beamtire sweep: continue with: beamtire sweep " << plan.spec.file << " --out "
      << plan.out_dir << " --resume\n";
  return kInterruptedExitCode;
}

int finish_sweep(const SweepPlan& plan, double wall_s, int workers, int threads, std::ostream& out,
                 std::ostream& err) {
  if (interrupt_requested()) return finish_interrupted_sweep(plan, err);
  const int n = static_cast<int>(plan.spec.cases.size());
  PartialFile f((fs::path(plan.out_dir) / "sweep.csv").string());
  f.write(sweep_csv_header(plan.spec) + "\n");
  int completed = 0, failed = 0, missing = 0;
  for (int i = 0; i < n; ++i) {
    // A row not reported back cannot happen unless a worker vanished: a failed row.
    if (!plan.rows[static_cast<std::size_t>(i)]) ++missing;
    const SweepRow r = row_or_failed(plan, i, "no result received");
    (r.completed ? completed : failed) += 1;
    f.write(sweep_csv_line(plan.spec, r) + "\n");
    if (!r.completed) {
      err << "beamtire sweep: " << sweep_case_dir_name(i, n) << " failed: " << r.message << "\n";
    }
  }
  f.commit();
  out << "beamtire sweep: " << n << " cases from " << plan.spec.file << ": " << completed
      << " completed, " << failed << " failed";
  if (plan.resumed > 0) out << " (" << plan.resumed << " completed earlier, kept)";
  out << "\n  ran " << plan.todo.size() << " in " << wall_s << " s wall, " << workers
      << " at once with " << threads << " thread" << (threads == 1 ? "" : "s") << " each\n"
      << "  results in " << (fs::path(plan.out_dir) / "sweep.csv").string() << "\n";
  (void)missing;
  return failed == 0 ? 0 : 1;
}

int run_sweep_local(const SweepOptions& opt, std::ostream& out, std::ostream& err) {
  SweepPlan plan;
  try {
    plan = plan_sweep(opt);
  } catch (const std::exception& e) {
    err << "beamtire: error: " << e.what() << "\n";
    return 2;
  }
  const auto t0 = Clock::now();
  const int todo = static_cast<int>(plan.todo.size());
  const int workers = std::max(1, std::min(opt.jobs, todo));
  const int threads = sweep_threads_per_case(workers, opt.threads);
  const int n = static_cast<int>(plan.spec.cases.size());
  SweepProgress progress(opt.progress, todo, workers, threads);
  std::atomic<int> next{0};
  std::mutex m;
  auto work = [&](int job) {
    // No new case after Ctrl-C; the running ones stop at their next step.
    for (int k = next++; k < todo && !interrupt_requested(); k = next++) {
      const int i = plan.todo[static_cast<std::size_t>(k)];
      SweepRow row = run_planned_case_or_fail(plan, i, threads, "job " + std::to_string(job));
      const std::lock_guard<std::mutex> lock(m);
      progress.case_done(row, sweep_case_dir_name(i, n));
      plan.rows[static_cast<std::size_t>(i)] = std::move(row);
    }
  };
  if (workers == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) pool.emplace_back(work, w);
    for (std::thread& t : pool) t.join();
  }
  progress.finish();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  try {
    return finish_sweep(plan, wall, workers, threads, out, err);
  } catch (const std::exception& e) {
    err << "beamtire: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace bt::engine
