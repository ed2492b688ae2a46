// LAMBDA (decorrelation + MLAMBDA search, m = 2) on float ambiguities of a simulated static
// dual-frequency double-difference model: n = 10, 20, 30 ambiguities = 5, 10, 15 satellites
// (besides the reference) on L1 and L2, code 0.3 m / phase 3 mm at zenith, 1/sin^2(el)
// weighting. "Instant" is a single epoch (the hard case for the search); "Short" 10 epochs
// with 2 cm of DD ionosphere left float (medium baseline).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "gnss/lambda.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLambda1 = 299792458.0 / 1575.42e6;
constexpr double kLambda2 = 299792458.0 / 1227.60e6;

struct Problem {
  Eigen::MatrixXd Q;
  Eigen::VectorXd a;
};

/// Normal equations of [baseline, DD iono (if iono_sigma > 0), N1, N2], inverted.
Problem makeProblem(int n_amb, int epochs, double iono_sigma, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uel(15 * kPi / 180, 75 * kPi / 180), uaz(0, 2 * kPi);
  const int n = n_amb / 2, ns = n + 1;
  std::vector<double> el(static_cast<size_t>(ns)), az(static_cast<size_t>(ns));
  for (size_t i = 0; i < el.size(); ++i) {
    el[i] = i == 0 ? 80 * kPi / 180 : uel(rng);
    az[i] = uaz(rng);
  }
  const int ni = iono_sigma > 0 ? n : 0, n0 = 3 + ni, np = n0 + 2 * n;
  const double gamma = (kLambda2 * kLambda2) / (kLambda1 * kLambda1);
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(np, np);
  if (ni > 0) normal.block(3, 3, ni, ni).diagonal().setConstant(1.0 / (iono_sigma * iono_sigma));
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, ns);
  C.col(0).setConstant(-1.0);
  C.rightCols(n).setIdentity();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (int t = 0; t < epochs; ++t) {
    Eigen::MatrixXd U(ns, 3);
    Eigen::VectorXd var(ns);
    for (int i = 0; i < ns; ++i) {
      const double e = el[static_cast<size_t>(i)] + 1e-4 * t, a = az[static_cast<size_t>(i)] + 2e-4 * t;
      U.row(i) << std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e);
      var[i] = 2.0 / (std::sin(e) * std::sin(e));
    }
    const Eigen::MatrixXd W = (C * var.asDiagonal() * C.transpose()).inverse();
    for (int f = 0; f < 2; ++f) {
      const double mu = f == 0 ? 1.0 : gamma;
      Eigen::MatrixXd Hc = Eigen::MatrixXd::Zero(n, np);
      Hc.leftCols(3) = C * U;
      if (ni > 0) Hc.block(0, 3, n, n) = mu * I;
      normal += Hc.transpose() * W * Hc / 0.09;
      Eigen::MatrixXd Hp = Hc;
      if (ni > 0) Hp.block(0, 3, n, n) = -mu * I;
      Hp.block(0, n0 + f * n, n, n) = (f == 0 ? kLambda1 : kLambda2) * I;
      normal += Hp.transpose() * W * Hp / 9e-6;
    }
  }
  Problem p;
  p.Q = normal.inverse().bottomRightCorner(2 * n, 2 * n);
  p.Q = 0.5 * (p.Q + p.Q.transpose());
  std::normal_distribution<double> g;
  Eigen::VectorXd e(2 * n);
  for (int i = 0; i < 2 * n; ++i) e[i] = g(rng);
  p.a = Eigen::MatrixXd(p.Q.llt().matrixL()) * e;
  for (int i = 0; i < 2 * n; ++i) p.a[i] += std::round(1e4 * g(rng));
  return p;
}

void runLambda(benchmark::State& state, int epochs, double iono) {
  const int n = static_cast<int>(state.range(0));
  std::vector<Problem> problems;
  for (uint32_t s = 0; s < 16; ++s) problems.push_back(makeProblem(n, epochs, iono, 100 + s));
  size_t k = 0;
  for (auto _ : state) {
    const Problem& p = problems[k++ % problems.size()];
    canyon::gnss::LambdaResult r = canyon::gnss::lambdaSearch(p.a, p.Q, 2);
    benchmark::DoNotOptimize(r);
  }
}

void BM_LambdaInstant(benchmark::State& state) { runLambda(state, 1, 0.0); }
void BM_LambdaShortIono(benchmark::State& state) { runLambda(state, 10, 0.02); }

void BM_Decorrelate(benchmark::State& state) {
  const Problem p = makeProblem(static_cast<int>(state.range(0)), 1, 0.0, 7);
  for (auto _ : state) {
    canyon::gnss::Decorrelation d = canyon::gnss::decorrelate(p.Q);
    benchmark::DoNotOptimize(d);
  }
}

}  // namespace

BENCHMARK(BM_LambdaInstant)->Arg(10)->Arg(20)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LambdaShortIono)->Arg(10)->Arg(20)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Decorrelate)->Arg(10)->Arg(20)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
