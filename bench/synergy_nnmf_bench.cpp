// Speed of the synergy library (pipeline/synergy/) on planted problems:
// 16 rows (muscles) × 10⁴ and 10⁵ samples, rank 4, planted W of sparseness
// 0.5, H ≥ 0 with 30 % zeros, 5 % Gaussian noise (MakePlantedNnmf, seed 2024).
//
//   build/bench/synergy_nnmf_bench                      all benchmarks
//   build/bench/synergy_nnmf_bench --write_matrices=DIR writes DIR/planted_16x10000.npy and
//                                                       DIR/planted_16x100000.npy and exits
//   build/bench/synergy_nnmf_bench --factorise=FILE.npy --rank=L [--tolerance=T] [--restarts=N]
//                                  [--threads=N] [--reps=R]
//                                                       one msk::Nnmf call (defaults of the CLI:
//                                                       tolerance 1e-6, 1 restart, 1 thread),
//                                                       prints JSON {time_s (min of R), vaf, ...}
// bench/synergy_vs_sklearn.sh runs the unconstrained benchmarks and
// scikit-learn on the same .npy files and prints the time ratios;
// bench/synergy_family.py (the benchmark family of docs/synergies.md §7) uses --factorise.
//
// Counters: vaf (uncentered VAF of the result), iterations (of the best
// restart, on all columns), coarse_iterations (of its coarse start on every
// 8th column, and recursively; each costs 1/8 of an iteration or less).
// Every NNMF here uses tolerance 1e-4 (scikit-learn's default `tol`), one
// restart and one thread unless the name says otherwise.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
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

// Reads a float64 .npy (either order) into a column-major matrix; empty on failure.
Eigen::MatrixXd ReadNpy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) return {};
  size_t header_length = 0;
  if (magic[6] == 1) {
    unsigned char le[2];
    in.read(reinterpret_cast<char*>(le), 2);
    header_length = le[0] | (le[1] << 8);
  } else {
    unsigned char le[4];
    in.read(reinterpret_cast<char*>(le), 4);
    header_length = le[0] | (le[1] << 8) | (le[2] << 16) | (static_cast<size_t>(le[3]) << 24);
  }
  std::string header(header_length, ' ');
  in.read(&header[0], static_cast<std::streamsize>(header_length));
  if (header.find("'<f8'") == std::string::npos) return {};
  const bool fortran = header.find("'fortran_order': True") != std::string::npos;
  const size_t open = header.find('(', header.find("'shape'"));
  long rows = 0, cols = 0;
  if (open == std::string::npos || std::sscanf(header.c_str() + open, "(%ld, %ld)", &rows, &cols) != 2) return {};
  Eigen::MatrixXd M(rows, cols);
  if (fortran) {
    in.read(reinterpret_cast<char*>(M.data()), static_cast<std::streamsize>(sizeof(double) * M.size()));
  } else {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R(rows, cols);
    in.read(reinterpret_cast<char*>(R.data()), static_cast<std::streamsize>(sizeof(double) * R.size()));
    M = R;
  }
  if (!in) return {};
  return M;
}

// --factorise mode: times msk::Nnmf on one matrix, as msk-synergies --in-matrix would run it.
int Factorise(int argc, char** argv) {
  std::string path;
  msk::NnmfOptions o;
  o.restarts = 1;
  o.threads = 1;
  int reps = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* key) -> const char* {
      const size_t k = std::strlen(key);
      return a.compare(0, k, key) == 0 ? argv[i] + k : nullptr;
    };
    if (const char* v = value("--factorise=")) path = v;
    else if (const char* v = value("--rank=")) o.rank = std::atoi(v);
    else if (const char* v = value("--tolerance=")) o.tolerance = std::atof(v);
    else if (const char* v = value("--restarts=")) o.restarts = std::atoi(v);
    else if (const char* v = value("--threads=")) o.threads = std::atoi(v);
    else if (const char* v = value("--seed=")) o.seed = std::strtoull(v, nullptr, 10);
    else if (const char* v = value("--reps=")) reps = std::atoi(v);
    else { std::fprintf(stderr, "unknown argument %s\n", argv[i]); return 2; }
  }
  const Eigen::MatrixXd A = ReadNpy(path);
  if (A.size() == 0) { std::fprintf(stderr, "cannot read %s (float64 .npy)\n", path.c_str()); return 2; }
  double best = 1e300;
  msk::NnmfResult r;
  for (int k = 0; k < reps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    r = msk::Nnmf(A, o);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, t);
  }
  std::printf("{\"matrix\": \"%s\", \"rank\": %d, \"time_s\": %.6f, \"vaf\": %.12f, \"objective\": %.12e, "
              "\"iterations\": %d, \"coarse_iterations\": %d, \"gram_iterations\": %d, \"gram_passes\": %.2f, "
              "\"best_restart\": %d, \"algorithm\": \"%s\", \"converged\": %s}\n",
              path.c_str(), o.rank, best, r.vaf, r.objective, r.iterations, r.coarse_iterations, r.gram_iterations,
              r.gram_passes, r.best_restart,
              r.algorithm.c_str(), r.outcome.converged() ? "true" : "false");
  return 0;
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
  state.counters["gram_iterations"] = r.gram_iterations;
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
    if (std::strncmp(argv[i], "--factorise=", 12) == 0) return Factorise(argc, argv);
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
