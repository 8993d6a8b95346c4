// The fixed-length pieces under CVODE (integrators/fixed_nvector.hpp, integrators/fixed_lu.hpp)
// against the SUNDIALS code they replace.
#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <flexgait/integrators/cvode.hpp>

#include <sundials/sundials_dense.h>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

using namespace flexgait;

namespace {

struct Vectors {
  SUNContext ctx = nullptr;
  std::vector<N_Vector> v;
  explicit Vectors(int n) {
    REQUIRE(SUNContext_Create(nullptr, &ctx) == 0);
    for (int i = 0; i < n; ++i) v.push_back(N_VNew_Serial(kNx, ctx));
  }
  ~Vectors() {
    for (N_Vector x : v) N_VDestroy(x);
    SUNContext_Free(&ctx);
  }
};

void fill(N_Vector v, std::mt19937& g) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  double* d = N_VGetArrayPointer(v);
  for (int i = 0; i < kNx; ++i) d[i] = u(g) * std::pow(10.0, static_cast<int>(u(g) * 2));
  d[3] = 0.0;  // a zero and a tiny one in every vector
  d[7] = 1e-300;
}

bool same_bits(N_Vector a, N_Vector b) {
  return std::memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b), sizeof(double) * kNx) == 0;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("the fixed-length vector operations are the serial library's to the bit", "[integrators][cvode]") {
  // vectors 0-2 inputs, 3-4 outputs (ours, the library's), 5-6 the aliased cases' copies
  Vectors s(7);
  std::mt19937 g(7);
  const double coefs[] = {1.0, -1.0, 0.0, 2.5, -2.5, 1e-7, -3.0};
  auto copy = [](N_Vector from, N_Vector to) { N_VScale_Serial(1.0, from, to); };
  for (int trial = 0; trial < 20; ++trial) {
    for (int i = 0; i < 3; ++i) fill(s.v[i], g);
    N_Vector x = s.v[0], y = s.v[1], w = s.v[2], ours = s.v[3], lib = s.v[4], xa = s.v[5], ya = s.v[6];
    for (double a : coefs)
      for (double b : coefs) {
        CAPTURE(trial, a, b);
        detail::fixed_nv::linear_sum(a, x, b, y, ours);
        N_VLinearSum_Serial(a, x, b, y, lib);
        CHECK(same_bits(ours, lib));
        // in place: z = y (the axpy cases), z = x
        copy(y, ya);
        detail::fixed_nv::linear_sum(a, x, b, ya, ya);
        N_VLinearSum_Serial(a, x, b, y, lib);
        CHECK(same_bits(ya, lib));
        copy(x, xa);
        detail::fixed_nv::linear_sum(a, xa, b, y, xa);
        N_VLinearSum_Serial(a, x, b, y, lib);
        CHECK(same_bits(xa, lib));
      }
    for (double c : coefs) {
      CAPTURE(trial, c);
      detail::fixed_nv::scale(c, x, ours);
      N_VScale_Serial(c, x, lib);
      CHECK(same_bits(ours, lib));
      copy(x, xa);
      detail::fixed_nv::scale(c, xa, xa);
      CHECK(same_bits(xa, lib));
      detail::fixed_nv::constant(c, ours);
      N_VConst_Serial(c, lib);
      CHECK(same_bits(ours, lib));
      detail::fixed_nv::add_const(x, c, ours);
      N_VAddConst_Serial(x, c, lib);
      CHECK(same_bits(ours, lib));
    }
    detail::fixed_nv::prod(x, y, ours);
    N_VProd_Serial(x, y, lib);
    CHECK(same_bits(ours, lib));
    detail::fixed_nv::div(x, w, ours);
    N_VDiv_Serial(x, w, lib);
    CHECK(same_bits(ours, lib));  // x / 0 included: the same infinity or NaN
    detail::fixed_nv::abs(x, ours);
    N_VAbs_Serial(x, lib);
    CHECK(same_bits(ours, lib));
    detail::fixed_nv::inv(x, ours);
    N_VInv_Serial(x, lib);
    CHECK(same_bits(ours, lib));
    CHECK(same_bits(detail::fixed_nv::dot(x, y), N_VDotProd_Serial(x, y)));
    CHECK(same_bits(detail::fixed_nv::max_norm(x), N_VMaxNorm_Serial(x)));
    CHECK(same_bits(detail::fixed_nv::wrms_norm(x, w), N_VWrmsNorm_Serial(x, w)));
    CHECK(same_bits(detail::fixed_nv::wsqr_sum(x, w), N_VWSqrSumLocal_Serial(x, w)));
    CHECK(same_bits(detail::fixed_nv::min(x), N_VMin_Serial(x)));
  }
}

TEST_CASE("CVODE's vectors and their clones carry the fixed-length operations", "[integrators][cvode]") {
  detail::CvodeSession cv;
  N_Vector c = N_VClone(cv.y());
  CHECK(c->ops->nvlinearsum == detail::fixed_nv::linear_sum);
  CHECK(c->ops->nvwrmsnorm == detail::fixed_nv::wrms_norm);
  CHECK(cv.y()->ops->nvscale == detail::fixed_nv::scale);
  N_VDestroy(c);
}

TEST_CASE("the fixed-size LU solves what SUNDIALS' dense LU solves, and fails where it fails", "[integrators][cvode]") {
  detail::CvodeSession cv;
  SUNLinearSolver ls = cv.ls();
  SUNMatrix A = cv.A();
  N_Vector b = N_VClone(cv.y()), x = N_VClone(cv.y());
  std::mt19937 g(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    // CVODE's Newton matrix: I - gamma J with the walking loop's scale of J
    Mat18 J;
    for (int i = 0; i < kNx * kNx; ++i) J.data()[i] = 1e3 * u(g);
    const Mat18 M = Mat18::Identity() - 1e-3 * J;
    std::memcpy(SM_DATA_D(A), M.data(), sizeof(double) * kNx * kNx);
    REQUIRE(SUNLinSolSetup(ls, A) == SUNLS_SUCCESS);
    Vec18 rhs;
    for (int i = 0; i < kNx; ++i) rhs(i) = u(g);
    Eigen::Map<Vec18>(N_VGetArrayPointer(b)) = rhs;
    REQUIRE(SUNLinSolSolve(ls, A, x, b, 0.0) == SUNLS_SUCCESS);
    const Vec18 ours = Eigen::Map<const Vec18>(N_VGetArrayPointer(x));
    // SUNDIALS' dense LU on the same matrix
    Mat18 L = M;
    double* cols[kNx];
    for (int c = 0; c < kNx; ++c) cols[c] = L.data() + kNx * c;
    sunindextype piv[kNx];
    REQUIRE(SUNDlsMat_denseGETRF(cols, kNx, kNx, piv) == 0);
    Vec18 theirs = rhs;
    SUNDlsMat_denseGETRS(cols, kNx, piv, theirs.data());
    CHECK((ours - theirs).norm() <= 1e-12 * theirs.norm());
    CHECK((M * ours - rhs).norm() <= 1e-13 * rhs.norm());
    // b and x the same vector
    REQUIRE(SUNLinSolSolve(ls, A, b, b, 0.0) == SUNLS_SUCCESS);
    CHECK((Eigen::Map<const Vec18>(N_VGetArrayPointer(b)) - ours).norm() == 0.0);
  }
  // singular: a recoverable failure (positive), as the dense solver's
  Mat18 S = Mat18::Identity();
  S.row(4).setZero();
  S.col(4).setZero();
  std::memcpy(SM_DATA_D(A), S.data(), sizeof(double) * kNx * kNx);
  CHECK(SUNLinSolSetup(ls, A) == SUNLS_LUFACT_FAIL);
  CHECK(SUNLinSolSetup(ls, A) > 0);
  CHECK(SUNLinSolLastFlag(ls) == SUNLS_LUFACT_FAIL);
  N_VDestroy(b);
  N_VDestroy(x);
}
