// Peer benchmark: flexgait's f(x, t) (PD torque law + contact) against Pinocchio's ABA on the
// same nine-DoF planar tree, with a startup cross-check of the mass matrix and of the
// contact-free forward dynamics, and the ratio of the median times from one run.
#include <benchmark/benchmark.h>
#include <flexgait/flexgait.hpp>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/multibody.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

// See bench/CMakeLists.txt: the prebuilt instantiations were compiled against cmeel-eigen, not
// the Eigen that flexgait uses.
#ifdef PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
#error "bench_pinocchio must instantiate Pinocchio against flexgait's Eigen (header-only use)"
#endif

using namespace flexgait;

namespace {

// The biped as a Pinocchio tree, and T = d q_pin / d q_flexgait.
//
// Pinocchio's revolute angles are relative and counterclockwise; flexgait's absolute
// counterclockwise segment angles are HAT = -theta, thigh = hip - theta, shank = thigh - knee,
// foot = shank + ankle, so the relative angles are hat = -theta, hip = hip, knee = -knee,
// ankle = ankle, and x, y (HAT CoM) map to the two prismatic joints: q_pin = T q, T a signed
// permutation (T^-1 = T^T).
struct PinocchioBiped {
  pinocchio::Model model;
  Mat9 T = Mat9::Zero();
};

PinocchioBiped build_pinocchio_biped(const Parameters& p) {
  using pinocchio::SE3;
  using Eigen::Vector3d;
  // Only m, the in-plane CoM and I_zz enter planar motion; I_xx = I_yy = I_zz keeps the
  // rotational inertia positive definite and physically consistent (triangle inequalities).
  auto planar_body = [](double mass, const Vector3d& com, double izz) {
    return pinocchio::Inertia(mass, com, Eigen::Matrix3d(Vector3d::Constant(izz).asDiagonal()));
  };
  auto below = [](double d) { return SE3(Eigen::Matrix3d::Identity(), Vector3d(0.0, -d, 0.0)); };

  PinocchioBiped b;
  pinocchio::Model& m = b.model;
  m.gravity.linear(Vector3d(0.0, -p.gravity, 0.0));
  auto set_map = [&](pinocchio::JointIndex j, int flexgait_index, double sign) {
    b.T(m.joints[j].idx_v(), flexgait_index) = sign;
  };

  const auto jx = m.addJoint(0, pinocchio::JointModelPX(), SE3::Identity(), "x");
  const auto jy = m.addJoint(jx, pinocchio::JointModelPY(), SE3::Identity(), "y");
  const auto jhat = m.addJoint(jy, pinocchio::JointModelRZ(), SE3::Identity(), "hat");
  m.appendBodyToJoint(jhat, planar_body(p.mass_hat, Vector3d::Zero(), p.inertia_hat));
  set_map(jx, kX, 1.0);
  set_map(jy, kY, 1.0);
  set_map(jhat, kTheta, -1.0);

  const double toe_forward = std::sqrt(p.length_foot * p.length_foot - p.foot_height * p.foot_height);
  const Vector3d ankle_to_toe = Vector3d(toe_forward, -p.foot_height, 0.0) / p.length_foot;
  for (int side = 0; side < 2; ++side) {
    const std::string s = side == kLeft ? "_left" : "_right";
    const int o = 3 * side;
    const auto hip = m.addJoint(jhat, pinocchio::JointModelRZ(), below(p.com_hat), "hip" + s);
    m.appendBodyToJoint(hip, planar_body(p.mass_thigh, Vector3d(0.0, -p.com_thigh, 0.0), p.inertia_thigh));
    const auto knee = m.addJoint(hip, pinocchio::JointModelRZ(), below(p.length_thigh), "knee" + s);
    m.appendBodyToJoint(knee, planar_body(p.mass_shank, Vector3d(0.0, -p.com_shank, 0.0), p.inertia_shank));
    const auto ankle = m.addJoint(knee, pinocchio::JointModelRZ(), below(p.length_shank), "ankle" + s);
    m.appendBodyToJoint(ankle, planar_body(p.mass_foot, p.com_foot * ankle_to_toe, p.inertia_foot));
    set_map(hip, kHipLeft + o, 1.0);
    set_map(knee, kKneeLeft + o, -1.0);
    set_map(ankle, kAnkleLeft + o, 1.0);
  }
  return b;
}

// The state of bench_rhs.cpp: standing, lowered 1 mm, small velocities (all contact branches).
Vec18 bench_state(const Model& m) {
  Vec18 x = standing_state(m);
  x(kY) -= 0.001;
  for (int i = kNq; i < kNx; ++i) x(i) = 0.01 * ((i * 7) % 5 - 2);
  return x;
}

PDControl bench_law(const Vec18& x) { return PDControl(Vec9(x.head<9>()), {1500, 1500, 1500}, {10, 10, 10}); }

// A posture with every angle nonzero and the feet well above the ground (no contact), so the
// contact-free dynamics of both libraries are comparable.
Vec18 generic_state() {
  Vec18 x;
  x << 0.12, 0.3, 2.0, 0.25, 0.4, 0.35, -0.15, 0.2, -0.3,  //
      0.5, -0.2, 0.1, 1.1, -0.7, 0.9, -1.3, 0.6, -0.4;
  return x;
}

double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(a.cwiseAbs().maxCoeff(), 1e-300);
}

// Returns false (and says why) when the two models disagree beyond 1e-9 relative.
bool cross_check() {
  const Model fm;
  const PinocchioBiped pb = build_pinocchio_biped(fm.parameters());
  pinocchio::Data data(pb.model);
  const double tol = 1e-9;
  bool ok = pb.model.nq == kNq && pb.model.nv == kNq;

  const Vec18 states[] = {bench_state(fm), generic_state()};
  for (const Vec18& x : states) {
    const Vec9 q = x.head<kNq>();
    pinocchio::crba(pb.model, data, Eigen::VectorXd(pb.T * q));
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    const Mat9 J_pin = pb.T.transpose() * data.M * pb.T;
    const double err = rel_diff(mass_matrix<double>(fm, q), J_pin);
    std::printf("cross-check mass matrix (y = %.4f m): max |J_flexgait - T^T M_pin T| / max |J| = %.3e\n", x(kY), err);
    ok = ok && err <= tol;
  }

  // Contact-free forward dynamics: qdd_pin = T qdd, tau_pin = T^-T U = T U.
  const Vec18 x = generic_state();
  const Vec9 q = x.head<kNq>(), w = x.tail<kNq>();
  if (contact_forces<double>(fm, q, w).cwiseAbs().maxCoeff() != 0.0) {
    std::printf("cross-check: the generic state unexpectedly touches the ground\n");
    return false;
  }
  const Vec9 U = bench_law(x).torque<double>(x, 0.0);
  pinocchio::aba(pb.model, data, Eigen::VectorXd(pb.T * q), Eigen::VectorXd(pb.T * w), Eigen::VectorXd(pb.T * U));
  const double err = rel_diff(pb.T * forward_dynamics<double>(fm, q, w, U), data.ddq);
  std::printf("cross-check forward dynamics (no contact): max |T qdd_flexgait - aba| / max |qdd| = %.3e\n", err);
  ok = ok && err <= tol;
  if (!ok) std::printf("cross-check FAILED (tolerance %.0e relative)\n", tol);
  return ok;
}

void BM_flexgait_rhs_pd_contact(benchmark::State& st) {
  const Model m;
  const Vec18 x = bench_state(m);
  const PDControl law = bench_law(x);
  for (auto _ : st) {
    Vec18 f = rhs<double>(m, law, x, 0.0);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_flexgait_rhs_pd_contact);

void BM_pinocchio_aba(benchmark::State& st) {
  const Model fm;
  const PinocchioBiped pb = build_pinocchio_biped(fm.parameters());
  pinocchio::Data data(pb.model);
  const Vec18 x = generic_state();
  const Eigen::VectorXd q = pb.T * x.head<kNq>(), v = pb.T * x.tail<kNq>();
  const Eigen::VectorXd tau = pb.T * bench_law(x).torque<double>(x, 0.0);
  for (auto _ : st) {
    pinocchio::aba(pb.model, data, q, v, tau);
    benchmark::DoNotOptimize(data.ddq.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_pinocchio_aba);

// Console output as usual, plus the per-benchmark median real time in ns: the "median"
// aggregate when repetitions produce one, else the median of the individual runs.
class MedianReporter : public benchmark::ConsoleReporter {
 public:
  using ConsoleReporter::ConsoleReporter;

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const double ns = r.GetAdjustedRealTime() * 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      const std::string& name = r.run_name.function_name;
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "median") aggregate_median_[name] = ns;
      } else if (!r.error_occurred) {
        samples_[name].push_back(ns);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

  // NaN when the benchmark did not run.
  double median_ns(const std::string& name) const {
    if (auto it = aggregate_median_.find(name); it != aggregate_median_.end()) return it->second;
    auto it = samples_.find(name);
    if (it == samples_.end() || it->second.empty()) return std::nan("");
    std::vector<double> v = it->second;
    const std::size_t n = v.size();
    std::nth_element(v.begin(), v.begin() + n / 2, v.end());
    const double hi = v[n / 2];
    if (n % 2) return hi;
    return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + n / 2));
  }

 private:
  std::map<std::string, double> aggregate_median_;
  std::map<std::string, std::vector<double>> samples_;
};

}  // namespace

int main(int argc, char** argv) {
  if (!cross_check()) return 1;

  // Ten repetitions unless the command line says otherwise (a later flag overrides this one).
  std::string default_reps = "--benchmark_repetitions=10";
  std::vector<char*> args(argv, argv + argc);
  args.insert(args.begin() + 1, default_reps.data());
  int nargs = static_cast<int>(args.size());
  benchmark::Initialize(&nargs, args.data());
  if (benchmark::ReportUnrecognizedArguments(nargs, args.data())) return 1;

  MedianReporter reporter(isatty(fileno(stdout)) ? benchmark::ConsoleReporter::OO_Defaults
                                                 : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const double t_rhs = reporter.median_ns("BM_flexgait_rhs_pd_contact");
  const double t_aba = reporter.median_ns("BM_pinocchio_aba");
  if (std::isfinite(t_rhs) && std::isfinite(t_aba)) {
    std::printf("median flexgait_rhs = %.2f ns, median pinocchio_aba = %.2f ns\n", t_rhs, t_aba);
    std::printf("ratio flexgait_rhs / pinocchio_aba = %.4f\n", t_rhs / t_aba);
  }
  return 0;
}
