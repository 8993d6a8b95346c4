// The serial N_Vector of SUNDIALS with its hot operations replaced by loops of the model's
// fixed length 18. CVODE calls some thirty vector operations a step (prediction, corrector,
// error test, error weights); the serial library's are written for any length and dispatch on
// their coefficients, and on the walking loop they were the largest part of "CVODE itself"
// (bench/bench_simulate.cpp). Each replacement does, element by element and case by case, the
// arithmetic of the serial operation it replaces (nvector_serial.c of SUNDIALS 6), so a run
// gives the same numbers to the bit (tests/cpp/test_cvode_kernels.cpp checks every operation
// against the library's). Clones (CVODE's work vectors, CVODES' sensitivities) copy the table.
#pragma once

#include "flexgait/model/types.hpp"

#include <nvector/nvector_serial.h>

#include <cmath>

namespace flexgait::detail {

namespace fixed_nv {

constexpr int N = kNx;

inline realtype* d(N_Vector v) { return NV_DATA_S(v); }

// w <- c v + w, the serial library's Vaxpy (its own cases for c = +-1).
inline void axpy(realtype c, const realtype* v, realtype* w) {
  if (c == 1.0) {
    for (int i = 0; i < N; ++i) w[i] += v[i];
  } else if (c == -1.0) {
    for (int i = 0; i < N; ++i) w[i] -= v[i];
  } else {
    for (int i = 0; i < N; ++i) w[i] += c * v[i];
  }
}

inline void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const realtype* xd = d(x);
  const realtype* yd = d(y);
  realtype* zd = d(z);
  // The serial operation's cases, in its order (each one rounds differently).
  if (b == 1.0 && z == y) return axpy(a, xd, zd);  // y <- a x + y
  if (a == 1.0 && z == x) return axpy(b, yd, zd);  // x <- b y + x
  if (a == 1.0 && b == 1.0) {
    for (int i = 0; i < N; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  if (a == 1.0 && b == -1.0) {
    for (int i = 0; i < N; ++i) zd[i] = xd[i] - yd[i];
    return;
  }
  if (a == -1.0 && b == 1.0) {
    for (int i = 0; i < N; ++i) zd[i] = yd[i] - xd[i];
    return;
  }
  if (a == 1.0) {  // z = b y + x
    for (int i = 0; i < N; ++i) zd[i] = (b * yd[i]) + xd[i];
    return;
  }
  if (b == 1.0) {  // z = a x + y
    for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) + yd[i];
    return;
  }
  if (a == -1.0) {  // z = b y - x
    for (int i = 0; i < N; ++i) zd[i] = (b * yd[i]) - xd[i];
    return;
  }
  if (b == -1.0) {  // z = a x - y
    for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) - yd[i];
    return;
  }
  if (a == b) {
    for (int i = 0; i < N; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (int i = 0; i < N; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

inline void constant(realtype c, N_Vector z) {
  realtype* zd = d(z);
  for (int i = 0; i < N; ++i) zd[i] = c;
}

inline void prod(N_Vector x, N_Vector y, N_Vector z) {
  const realtype *xd = d(x), *yd = d(y);
  realtype* zd = d(z);
  for (int i = 0; i < N; ++i) zd[i] = xd[i] * yd[i];
}

inline void div(N_Vector x, N_Vector y, N_Vector z) {
  const realtype *xd = d(x), *yd = d(y);
  realtype* zd = d(z);
  for (int i = 0; i < N; ++i) zd[i] = xd[i] / yd[i];
}

inline void scale(realtype c, N_Vector x, N_Vector z) {
  const realtype* xd = d(x);
  realtype* zd = d(z);
  if (c == 1.0) {
    for (int i = 0; i < N; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (int i = 0; i < N; ++i) zd[i] = -xd[i];
  } else {
    for (int i = 0; i < N; ++i) zd[i] = c * xd[i];
  }
}

inline void abs(N_Vector x, N_Vector z) {
  const realtype* xd = d(x);
  realtype* zd = d(z);
  for (int i = 0; i < N; ++i) zd[i] = std::fabs(xd[i]);
}

inline void inv(N_Vector x, N_Vector z) {
  const realtype* xd = d(x);
  realtype* zd = d(z);
  for (int i = 0; i < N; ++i) zd[i] = 1.0 / xd[i];
}

inline void add_const(N_Vector x, realtype b, N_Vector z) {
  const realtype* xd = d(x);
  realtype* zd = d(z);
  for (int i = 0; i < N; ++i) zd[i] = xd[i] + b;
}

inline realtype dot(N_Vector x, N_Vector y) {
  const realtype *xd = d(x), *yd = d(y);
  realtype s = 0.0;
  for (int i = 0; i < N; ++i) s += xd[i] * yd[i];
  return s;
}

inline realtype max_norm(N_Vector x) {
  const realtype* xd = d(x);
  realtype m = 0.0;
  for (int i = 0; i < N; ++i)
    if (std::fabs(xd[i]) > m) m = std::fabs(xd[i]);
  return m;
}

inline realtype wsqr_sum(N_Vector x, N_Vector w) {
  const realtype *xd = d(x), *wd = d(w);
  realtype s = 0.0;
  for (int i = 0; i < N; ++i) {
    const realtype p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

inline realtype wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqr_sum(x, w) / N); }

inline realtype min(N_Vector x) {
  const realtype* xd = d(x);
  realtype m = xd[0];
  for (int i = 1; i < N; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

}  // namespace fixed_nv

// Installs the fixed-length operations in v's table (v must be serial of length kNx).
inline void use_fixed_length_ops(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = fixed_nv::linear_sum;
  o->nvconst = fixed_nv::constant;
  o->nvprod = fixed_nv::prod;
  o->nvdiv = fixed_nv::div;
  o->nvscale = fixed_nv::scale;
  o->nvabs = fixed_nv::abs;
  o->nvinv = fixed_nv::inv;
  o->nvaddconst = fixed_nv::add_const;
  o->nvdotprod = fixed_nv::dot;
  o->nvdotprodlocal = fixed_nv::dot;
  o->nvmaxnorm = fixed_nv::max_norm;
  o->nvmaxnormlocal = fixed_nv::max_norm;
  o->nvwrmsnorm = fixed_nv::wrms_norm;
  o->nvwsqrsumlocal = fixed_nv::wsqr_sum;
  o->nvmin = fixed_nv::min;
  o->nvminlocal = fixed_nv::min;
}

}  // namespace flexgait::detail
