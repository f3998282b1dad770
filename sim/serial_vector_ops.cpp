#include "sim/serial_vector_ops.hpp"

#include <nvector/nvector_serial.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

// Each operation below does what the same-named N_V*_Serial function of SUNDIALS 6.4
// (src/nvector/serial/nvector_serial.c) does, case for case: a change of case would change
// the rounding (c (x + y) is not a x + b y).

namespace tiltops::sim {
namespace {

using Index = sunindextype;

Index Length(N_Vector v) { return NV_LENGTH_S(v); }
double* Data(N_Vector v) { return NV_DATA_S(v); }

// f(i) for i in [0, n), in order. The truth state's eight elements get a loop of fixed
// count, unrolled: at that length an operation is otherwise mostly loop control.
constexpr Index kTruthLength = 8;
template <typename F>
inline void ForEach(Index n, F f) {
  if (n == kTruthLength) {
#pragma GCC unroll 8
    for (Index i = 0; i < kTruthLength; ++i) f(i);
  } else {
    for (Index i = 0; i < n; ++i) f(i);
  }
}

// Two elements at once (GCC's vector extension: + − × of two doubles, a scalar operand
// broadcast). Each element's operations, and their rounding, are the scalar ones: only the
// count of instructions changes. z may be x or y exactly (CVODE's in-place calls): a pair is
// read before it is written, and pairs do not overlap.
using Pair = double __attribute__((vector_size(16)));
inline Pair LoadPair(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void StorePair(double* p, Pair v) { std::memcpy(p, &v, sizeof v); }

// z[i] = f(x[i]) element by element, a pair at a time for the truth state; f is generic
// (called with a double or a Pair).
template <typename F>
inline void Map(const double* xd, double* zd, Index n, F f) {
  if (n == kTruthLength) {
#pragma GCC unroll 4
    for (Index i = 0; i < kTruthLength; i += 2) StorePair(zd + i, f(LoadPair(xd + i)));
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = f(xd[i]);
  }
}

// z[i] = f(x[i], y[i]) element by element (z may be x or y), as Map.
template <typename F>
inline void Map2(const double* xd, const double* yd, double* zd, Index n, F f) {
  if (n == kTruthLength) {
#pragma GCC unroll 4
    for (Index i = 0; i < kTruthLength; i += 2) StorePair(zd + i, f(LoadPair(xd + i), LoadPair(yd + i)));
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = f(xd[i], yd[i]);
  }
}

void Copy(N_Vector x, N_Vector z) {
  Map(Data(x), Data(z), Length(x), [](auto p) { return p; });
}

// y <- a x + y, with the serial version's cases for a = ±1.
void Axpy(double a, N_Vector x, N_Vector y) {
  const double* xd = Data(x);
  double* yd = Data(y);
  const Index n = Length(x);
  if (a == 1.0) {
    Map2(yd, xd, yd, n, [](auto p, auto q) { return p + q; });
  } else if (a == -1.0) {
    Map2(yd, xd, yd, n, [](auto p, auto q) { return p - q; });
  } else {
    Map2(yd, xd, yd, n, [a](auto p, auto q) { return p + a * q; });
  }
}

// z = f(x[i], y[i]) element by element (z may be x or y).
template <typename F>
void Zip(N_Vector x, N_Vector y, N_Vector z, F f) {
  Map2(Data(x), Data(y), Data(z), Length(x), f);
}

void LinearSum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) return Axpy(a, x, y);
  if (a == 1.0 && z == x) return Axpy(b, y, x);
  if (a == 1.0 && b == 1.0) return Zip(x, y, z, [](auto p, auto q) { return p + q; });
  if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {
    const bool test = a == 1.0 && b == -1.0;
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return Zip(v2, v1, z, [](auto p, auto q) { return p - q; });
  }
  if (a == 1.0 || b == 1.0) {
    const bool test = a == 1.0;
    const double c = test ? b : a;
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return Zip(v1, v2, z, [c](auto p, auto q) { return (c * p) + q; });
  }
  if (a == -1.0 || b == -1.0) {
    const bool test = a == -1.0;
    const double c = test ? b : a;
    N_Vector v1 = test ? y : x, v2 = test ? x : y;
    return Zip(v1, v2, z, [c](auto p, auto q) { return (c * p) - q; });
  }
  if (a == b) return Zip(x, y, z, [a](auto p, auto q) { return a * (p + q); });
  if (a == -b) return Zip(x, y, z, [a](auto p, auto q) { return a * (p - q); });
  Zip(x, y, z, [a, b](auto p, auto q) { return (a * p) + (b * q); });
}

void Const(double c, N_Vector z) {
  double* zd = Data(z);
  ForEach(Length(z), [&](Index i) { zd[i] = c; });
}

void Scale(double c, N_Vector x, N_Vector z) {
  const Index n = Length(x);
  if (z == x) {
    double* xd = Data(x);
    Map(xd, xd, n, [c](auto p) { return p * c; });
    return;
  }
  const double* xd = Data(x);
  double* zd = Data(z);
  if (c == 1.0) {
    Copy(x, z);
  } else if (c == -1.0) {
    Map(xd, zd, n, [](auto p) { return -p; });
  } else {
    Map(xd, zd, n, [c](auto p) { return c * p; });
  }
}

void Abs(N_Vector x, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  ForEach(Length(x), [&](Index i) { zd[i] = std::fabs(xd[i]); });
}

void Inv(N_Vector x, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  Map(xd, zd, Length(x), [](auto p) { return 1.0 / p; });
}

void AddConst(N_Vector x, double b, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  Map(xd, zd, Length(x), [b](auto p) { return p + b; });
}

double WSqrSumLocal(N_Vector x, N_Vector w) {
  const double* xd = Data(x);
  const double* wd = Data(w);
  const Index n = Length(x);
  double sum = 0.0;
  if (n == kTruthLength) {  // the squares a pair at a time, their sum in order
    double squares[kTruthLength];
    Map2(xd, wd, squares, n, [](auto p, auto q) {
      const auto r = p * q;
      return r * r;
    });
#pragma GCC unroll 8
    for (Index i = 0; i < kTruthLength; ++i) sum += squares[i];
    return sum;
  }
  for (Index i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;  // in order, as the serial version sums
  }
  return sum;
}

double WrmsNorm(N_Vector x, N_Vector w) {
  const double mean = WSqrSumLocal(x, w) / static_cast<double>(Length(x));
  return mean <= 0.0 ? 0.0 : std::sqrt(mean);
}

double MaxNorm(N_Vector x) {
  const double* xd = Data(x);
  double max = 0.0;
  for (Index i = 0, n = Length(x); i < n; ++i) {
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  }
  return max;
}

double Min(N_Vector x) {
  const double* xd = Data(x);
  double min = xd[0];
  for (Index i = 1, n = Length(x); i < n; ++i) {
    if (xd[i] < min) min = xd[i];
  }
  return min;
}

void Compare(double c, N_Vector x, N_Vector z) {
  const double* xd = Data(x);
  double* zd = Data(z);
  ForEach(Length(x), [&](Index i) { zd[i] = std::fabs(xd[i]) >= c ? 1.0 : 0.0; });
}

// The fused operations as sundials_nvector.c runs them for a vector without its own.
int LinearCombination(int nvec, double* c, N_Vector* X, N_Vector z) {
  Scale(c[0], X[0], z);
  for (int i = 1; i < nvec; ++i) LinearSum(c[i], X[i], 1.0, z, z);
  return 0;
}

int ScaleAddMulti(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) LinearSum(a[i], x, 1.0, Y[i], Z[i]);
  return 0;
}

int ScaleVectorArray(int nvec, double* c, N_Vector* X, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) Scale(c[i], X[i], Z[i]);
  return 0;
}

}  // namespace

void UseCompiledSerialOps(N_Vector v) {
  if (v == nullptr || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) {
    throw std::invalid_argument("UseCompiledSerialOps: not a serial N_Vector");
  }
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvscale = Scale;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvwrmsnorm = WrmsNorm;
  ops->nvwsqrsumlocal = WSqrSumLocal;
  ops->nvmaxnorm = MaxNorm;
  ops->nvmin = Min;
  ops->nvcompare = Compare;
  ops->nvlinearcombination = LinearCombination;
  ops->nvscaleaddmulti = ScaleAddMulti;
  ops->nvscalevectorarray = ScaleVectorArray;
}

}  // namespace tiltops::sim
