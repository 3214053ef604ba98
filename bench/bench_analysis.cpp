// Analysis benchmark: the whole analysis of the paper's Table 3 (three designs, BFE and SE,
// stepwise elimination and PCA), as `ft4dem analyze` does it. SPEC: under a second.
#include <benchmark/benchmark.h>

#include "analysis/analyze.hpp"

namespace {
void BM_AnalyzeTable3(benchmark::State& state) {
  using namespace ft4dem::analysis;
  const CsvTable table = CsvTable::read(std::string(FT4DEM_SOURCE_DIR) + "/examples/wilkinson2017/table3.csv");
  AnalyzeOptions o;
  o.designs = {"full", "half", "quarter"};
  for (auto _ : state) {
    AnalysisResults r = analyze(table, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["designs"] = 3;
}
}  // namespace

BENCHMARK(BM_AnalyzeTable3)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
