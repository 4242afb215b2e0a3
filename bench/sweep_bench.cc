// Parallel sweeps: the same sweep with --jobs 1 and --jobs N in one process, the speedup as a
// ratio, and a check that both tables are byte-identical.
//   ftlab_bench_sweep [--jobs N] [--repeat R]   (default N = cores, R = 3; best of R each)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>

#include "common/allocator.h"
#include "sim/batch.h"

int main(int argc, char** argv) {
  ftlab::KeepLargeAllocationsInHeap();  // as the ftlab CLI does
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::printf("Usage: ftlab_bench_sweep [--jobs N] [--repeat R]\n"
                  "Three sweeps with --jobs 1 and --jobs N (default: the cores) in one process: the\n"
                  "speedup, the machine's own 2-thread ceiling, and whether the tables are identical\n"
                  "(best of R = 3 repeats). Run from the repository's folder.\n");
      return 0;
    }
    if ((a == "--jobs" || a == "--repeat") && i + 1 < argc) {
      (a == "--jobs" ? jobs : repeat) = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "ftlab_bench_sweep: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  struct Case {
    const char* file;
    const char* vary;
  };
  const Case cases[] = {
      {"scenarios/fig4_force.yaml",
       "environment.contact_time_constant=0.002,0.003,0.004,0.005,0.007,0.01,0.015,0.02"},
      {"scenarios/fig5_torque.yaml", "phases.0.gains.torque.ki=600,800,1000,1200,1400,1600,1800,2000"},
      {"scenarios/fig3_positioning.yaml", "phases.1.gains.bandwidth=30,35,40,45"},
  };
  using Clock = std::chrono::steady_clock;
  std::printf("%-34s %5s %10s %10s %8s %10s\n", "sweep", "runs", "1 job s", "N jobs s", "speedup",
              "identical");
  bool all_same = true;
  for (const Case& c : cases) {
    const std::vector<ftlab::SweepAxis> axes = {ftlab::ParseSweepAxis(c.vary)};
    double best[2] = {1e300, 1e300};
    std::string csv[2];
    size_t runs = 0;
    for (int r = 0; r < repeat; ++r) {
      for (int k = 0; k < 2; ++k) {
        const auto t0 = Clock::now();
        const auto rows = ftlab::RunSweep(c.file, axes, {}, k == 0 ? 1 : jobs);
        best[k] = std::min(best[k], std::chrono::duration<double>(Clock::now() - t0).count());
        csv[k] = ftlab::SweepCsv(axes, rows);
        runs = rows.size();
      }
    }
    const bool same = csv[0] == csv[1];
    all_same = all_same && same;
    std::printf("%-34s %5zu %10.3f %10.3f %7.2fx %10s\n", c.file, runs, best[0], best[1],
                best[0] / best[1], same ? "yes" : "NO");
  }
  // The machine's own ceiling right now: the same CPU-bound work (bare mj_step on the shipped arm)
  // once on one thread, then on `jobs` threads at the same time, each with its own model and data.
  {
    char err[300] = "";
    mjModel* m = mj_loadXML("mjcf/arm6.xml", nullptr, err, sizeof(err));
    if (m) {
      auto work = [&] {
        mjModel* mm = mj_copyModel(nullptr, m);
        mjData* d = mj_makeData(mm);
        for (int k = 0; k < 20000; ++k) mj_step(mm, d);
        mj_deleteData(d);
        mj_deleteModel(mm);
      };
      double one = 1e300, many = 1e300;
      for (int r = 0; r < repeat; ++r) {
        auto t0 = Clock::now();
        work();
        one = std::min(one, std::chrono::duration<double>(Clock::now() - t0).count());
        t0 = Clock::now();
        std::vector<std::thread> pool;
        for (int j = 0; j < jobs; ++j) pool.emplace_back(work);
        for (auto& t : pool) t.join();
        many = std::min(many, std::chrono::duration<double>(Clock::now() - t0).count());
      }
      std::printf("%-34s %5d %10.3f %10.3f %7.2fx %10s\n", "ceiling: independent mj_step loops",
                  jobs, jobs * one, many, jobs * one / many, "-");
      mj_deleteModel(m);
    }
  }
  std::printf("jobs = %d (the ceiling row: %d loops one after another vs at the same time)\n", jobs, jobs);
  return all_same ? 0 : 1;
}
