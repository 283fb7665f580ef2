// Speed of the synergy library (pipeline/synergy/) on planted problems:
// 16 rows (muscles) × 10⁴ and 10⁵ samples, rank 4, planted W of sparseness
// 0.5, H ≥ 0 with 30 % zeros, 5 % Gaussian noise (MakePlantedNnmf, seed 2024).
//
//   build/bench/synergy_nnmf_bench                      all benchmarks
//   build/bench/synergy_nnmf_bench --write_matrices=DIR writes DIR/planted_16x10000.npy and
//                                                       DIR/planted_16x100000.npy and exits
// bench/synergy_vs_sklearn.sh runs the unconstrained benchmarks and
// scikit-learn on the same .npy files and prints the time ratios.
//
// Counters: vaf (uncentered VAF of the result), iterations (of the best
// restart, on all columns), coarse_iterations (of its coarse start on every
// 8th column, and recursively; each costs 1/8 of an iteration or less).
// Every NNMF here uses tolerance 1e-4 (scikit-learn's default `tol`), one
// restart and one thread unless the name says otherwise.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "pipeline/synergy/nnmf.h"
#include "pipeline/synergy/planted.h"
#include "pipeline/synergy/sparseness.h"

namespace {

constexpr int kRank = 4;
constexpr double kTolerance = 1e-4;

const msk::PlantedNnmf& Problem(int cols) {
  static std::map<int, msk::PlantedNnmf> cache;
  auto it = cache.find(cols);
  if (it == cache.end()) {
    msk::PlantedNnmfOptions p;
    p.rows = 16;
    p.cols = cols;
    p.rank = kRank;
    p.sparseness_w = 0.5;
    p.h_zero_fraction = 0.3;
    p.noise = 0.05;
    p.seed = 2024;
    it = cache.emplace(cols, msk::MakePlantedNnmf(p)).first;
  }
  return it->second;
}

// NumPy .npy v1.0: float64 little-endian, Fortran (column-major) order, so
// Eigen's storage is written as is.
bool WriteNpy(const std::string& path, const Eigen::MatrixXd& M) {
  std::string header = "{'descr': '<f8', 'fortran_order': True, 'shape': (" +
                       std::to_string(M.rows()) + ", " + std::to_string(M.cols()) + "), }";
  const size_t preamble = 10;  // magic (6) + version (2) + header length (2)
  const size_t total = ((preamble + header.size() + 1 + 63) / 64) * 64;
  header.append(total - preamble - header.size() - 1, ' ');
  header.push_back('\n');
  std::ofstream out(path, std::ios::binary);
  const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.write(reinterpret_cast<const char*>(magic), 8);
  const uint16_t length = static_cast<uint16_t>(header.size());
  const unsigned char le[2] = {static_cast<unsigned char>(length & 0xff),
                               static_cast<unsigned char>(length >> 8)};
  out.write(reinterpret_cast<const char*>(le), 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(reinterpret_cast<const char*>(M.data()),
            static_cast<std::streamsize>(sizeof(double) * M.size()));
  return static_cast<bool>(out);
}

msk::NnmfOptions BaseOptions() {
  msk::NnmfOptions o;
  o.rank = kRank;
  o.tolerance = kTolerance;
  o.restarts = 1;
  o.threads = 1;
  o.seed = 1;
  return o;
}

void Run(benchmark::State& state, const msk::NnmfOptions& o) {
  const msk::PlantedNnmf& p = Problem(static_cast<int>(state.range(0)));
  msk::NnmfResult r;
  for (auto _ : state) {
    r = msk::Nnmf(p.A, o);
    benchmark::DoNotOptimize(r.W.data());
  }
  state.counters["vaf"] = r.vaf;
  state.counters["iterations"] = r.iterations;
  state.counters["coarse_iterations"] = r.coarse_iterations;
  state.counters["true_vaf"] = p.true_vaf;
}

// The unconstrained solver msk uses (HALS with extrapolation).
// range(1): 0 = random start (msk's default), 1 = NNDSVDa start (scikit-learn's default).
void BM_NnmfHals(benchmark::State& state) {
  msk::NnmfOptions o = BaseOptions();
  o.init = state.range(1) == 1 ? msk::NnmfInit::kNndsvda : msk::NnmfInit::kRandom;
  Run(state, o);
}
BENCHMARK(BM_NnmfHals)
    ->ArgsProduct({{10000, 100000}, {0, 1}})
    ->ArgNames({"n", "nndsvda"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Plain HALS (no extrapolation), for the record.
void BM_NnmfHalsPlain(benchmark::State& state) {
  msk::NnmfOptions o = BaseOptions();
  o.extrapolate = false;
  Run(state, o);
}
BENCHMARK(BM_NnmfHalsPlain)->Arg(10000)->Arg(100000)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();

// Lee & Seung multiplicative updates, capped at 1000 iterations.
void BM_NnmfMultiplicative(benchmark::State& state) {
  msk::NnmfOptions o = BaseOptions();
  o.unconstrained_solver = msk::NnmfUnconstrainedSolver::kMultiplicative;
  o.max_iterations = 1000;
  Run(state, o);
}
BENCHMARK(BM_NnmfMultiplicative)->Arg(10000)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();

// Hoyer's sparse NNMF at the planted sparseness; range(1): 0 = Eq. 25 (MU) on H, 1 = HALS on H.
void BM_NnmfSparse(benchmark::State& state) {
  msk::NnmfOptions o = BaseOptions();
  o.sparseness_w = 0.5;
  o.h_update = state.range(1) == 1 ? msk::NnmfHUpdate::kHals : msk::NnmfHUpdate::kMultiplicative;
  o.max_iterations = 3000;
  Run(state, o);
}
BENCHMARK(BM_NnmfSparse)
    ->ArgsProduct({{10000}, {0, 1}})
    ->ArgNames({"n", "hals_h"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Eight restarts on one and two threads (same result, bit for bit).
void BM_NnmfRestarts(benchmark::State& state) {
  msk::NnmfOptions o = BaseOptions();
  o.restarts = 8;
  o.threads = static_cast<int>(state.range(1));
  Run(state, o);
}
BENCHMARK(BM_NnmfRestarts)
    ->ArgsProduct({{10000}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The exact sparseness projection of one 16-vector (inner loop of Hoyer's W step).
void BM_ProjectSparse(benchmark::State& state) {
  Eigen::VectorXd x(16);
  for (int i = 0; i < 16; ++i) x[i] = std::sin(1.7 * i) + 0.3;
  const double l1 = msk::L1ForSparseness(16, 0.5, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(msk::ProjectSparse(x, l1, 1.0).data());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ProjectSparse);

}  // namespace

int main(int argc, char** argv) {
  const char* flag = "--write_matrices=";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], flag, std::strlen(flag)) == 0) {
      const std::string dir = argv[i] + std::strlen(flag);
      for (int cols : {10000, 100000}) {
        const std::string path = dir + "/planted_16x" + std::to_string(cols) + ".npy";
        if (!WriteNpy(path, Problem(cols).A)) {
          std::fprintf(stderr, "cannot write %s\n", path.c_str());
          return 1;
        }
        std::printf("%s true_vaf=%.9f\n", path.c_str(), Problem(cols).true_vaf);
      }
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
