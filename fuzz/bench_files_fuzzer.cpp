// The files `stillslam bench` reads: its job list (first byte even) through parse_bench_jobs(),
// and a job's stats.json and metrics.json (first byte odd; the two separated by a NUL byte)
// through bench_row_from_json() and the tables made of the row.
#include <nlohmann/json.hpp>

#include "fuzz_input.hpp"
#include "stillslam/benchmark/bench_jobs.hpp"
#include "stillslam/benchmark/bench_results.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stillslam;
  if (size == 0) {
    return 0;
  }
  const auto text = fuzz::as_text(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    fuzz::expect_error_or_success([&] {
      for (const auto& job : parse_bench_jobs(text, "/bench", "jobs.json")) {
        (void)shell_command(run_arguments(job, "/out"));
      }
    });
    return 0;
  }
  const auto split = text.find('\0');
  const auto stats = nlohmann::json::parse(text.substr(0, split), nullptr, false);
  if (stats.is_discarded()) {
    return 0;  // not JSON: read_json_file's Error, tested in the unit tests
  }
  std::optional<nlohmann::json> metrics;
  if (split != std::string_view::npos) {
    metrics = nlohmann::json::parse(text.substr(split + 1), nullptr, false);
    if (metrics->is_discarded()) {
      return 0;
    }
  }
  fuzz::expect_error_or_success([&] {
    BenchRow row;
    row.name = "job";
    const auto rows = {bench_row_from_json(row, stats, "stats.json", metrics, "metrics.json")};
    (void)bench_markdown(rows);
    (void)bench_json(rows).dump(1, ' ', false, nlohmann::json::error_handler_t::replace);
  });
  return 0;
}
