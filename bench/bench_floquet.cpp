// One monodromy matrix at a new gain set (variational equations, CVODES) on the provisional
// knee-bend reference; medians over gain sets, with the step count per period.
#include <flexgait/flexgait.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

using namespace flexgait;

int main() {
  const Model m;
  const JointReference ref = knee_bend_reference(m);
  Vec9 q = Vec9::Zero(), qd = q, qdd = q;
  ref.evaluate(0.0, q, qd, qdd);
  Eigen::Matrix<double, 6, 1> guess;
  guess << 0, 0, standing_state(m, q)(kY), 0, 0, 0;
  const ReferenceCycle cycle = make_reference_cycle(m, ref, find_periodic_orbit(m, ref, guess));
  std::vector<double> wall, fd_wall;
  std::vector<long> steps;
  for (double P : {1500.0, 1300.0, 1100.0, 900.0, 700.0}) {
    const TrackingLaw law(m, cycle, {P, P, P}, {10, 10, 10});
    const MonodromyResult r = monodromy_variational(m, law, cycle.state(0.0), 0.0, cycle.period);
    wall.push_back(r.wall_time);
    steps.push_back(r.n_steps);
    if (P == 1500.0) {
      MonodromyOptions fo;
      fo.rtol = 1e-12;
      fo.atol = 1e-14;
      fo.fd_step = 1e-5;
      fd_wall.push_back(monodromy_finite_difference(m, law, cycle.state(0.0), 0.0, cycle.period, fo).wall_time);
    }
  }
  std::sort(wall.begin(), wall.end());
  std::sort(steps.begin(), steps.end());
  const double med = wall[wall.size() / 2];
  std::printf("monodromy at a new gain set (variational, CVODES rtol 1e-10): median %.1f ms over %zu gain sets "
              "(target <= 20 ms: %s), median %ld steps per period\n",
              1e3 * med, wall.size(), med <= 0.020 ? "met" : "NOT met", steps[steps.size() / 2]);
  std::printf("finite-difference route (36 CVODE runs, rtol 1e-12): %.1f ms; ratio FD / variational = %.2f\n", 1e3 * fd_wall[0],
              fd_wall[0] / med);
  return 0;
}
