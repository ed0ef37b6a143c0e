// rsc-benchmarks: Google Benchmark's main, after the benchmarks whose list
// depends on the scenes shipped under scenes/ have been registered.
#include <benchmark/benchmark.h>

#include "bench_common.h"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  rsc::bench::registerSceneBenchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
