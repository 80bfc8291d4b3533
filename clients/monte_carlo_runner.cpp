#include "monte_carlo_runner.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace nadc::cli {

std::vector<MonteCarloRun> runMonteCarlo(const std::vector<MonteCarloConfiguration>& configurations,
                                         const std::vector<KeyDistribution>& vary,
                                         std::uint64_t base_seed,
                                         const std::vector<std::size_t>& run_indices, unsigned jobs,
                                         const PlantEngineFactory& make_plant) {
  std::vector<MonteCarloRun> runs(run_indices.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  const auto work = [&] {
    for (std::size_t slot = next++; slot < runs.size() && !failed; slot = next++) {
      try {
        MonteCarloRun& run = runs[slot];
        run.index = run_indices[slot];
        for (std::size_t c = 0; c < configurations.size(); ++c) {
          std::vector<std::string> drawn;
          const Scenario s =
              drawScenario(configurations[c].scenario, vary, base_seed, run.index, &drawn);
          if (c == 0) {
            run.seed = s.seed;
            run.drawn = std::move(drawn);
          }
          run.figures.push_back(runFigures(s, configurations[c].kind, make_plant));
        }
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
    }
  };
  const unsigned threads =
      std::max(1u, std::min(jobs, static_cast<unsigned>(std::max<std::size_t>(1, runs.size()))));
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
  return runs;
}

}  // namespace nadc::cli
