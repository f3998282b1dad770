// The compiled serial vector operations (sim/serial_vector_ops.hpp) against SUNDIALS' own
// N_V*_Serial functions, bit for bit: for every special case of the coefficients, for
// outputs that alias an input, and for the fused operations against the sequence
// sundials_nvector.c runs when a vector has none.
#include "sim/serial_vector_ops.hpp"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace tiltops::sim {
namespace {

constexpr int kLength = 8;  // the truth state (the compiled ops unroll this length)

class SerialVectorOps : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0); }
  void TearDown() override {
    for (N_Vector v : made_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
  }

  // A plain serial vector and a compiled one with the same random contents.
  N_Vector Plain() { return Keep(N_VNew_Serial(length_, ctx_)); }
  N_Vector Compiled() {
    N_Vector v = Plain();
    UseCompiledSerialOps(v);
    return v;
  }
  void Fill(N_Vector a, N_Vector b) {
    for (int i = 0; i < length_; ++i) {
      // Magnitudes over many decades, both signs: where rounding differs, it shows.
      const double x = std::ldexp(uniform_(rng_) - 0.5, static_cast<int>(exponent_(rng_)));
      NV_Ith_S(a, i) = NV_Ith_S(b, i) = x;
    }
  }
  static bool Same(N_Vector a, N_Vector b) {
    return NV_LENGTH_S(a) == NV_LENGTH_S(b) &&
           std::memcmp(NV_DATA_S(a), NV_DATA_S(b), sizeof(double) * static_cast<size_t>(NV_LENGTH_S(a))) == 0;
  }
  // Every special case of the coefficients, with the output aliasing neither, x or y.
  void CheckLinearSum();
  static bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

  SUNContext ctx_ = nullptr;
  int length_ = kLength;
  std::mt19937_64 rng_{20261216};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uniform_int_distribution<int> exponent_{-30, 10};

 private:
  N_Vector Keep(N_Vector v) {
    made_.push_back(v);
    return v;
  }
  std::vector<N_Vector> made_;
};

TEST_F(SerialVectorOps, ClonesInheritTheCompiledOps) {
  N_Vector v = Compiled();
  N_Vector c = N_VClone(v);
  EXPECT_EQ(c->ops->nvlinearsum, v->ops->nvlinearsum);
  EXPECT_NE(c->ops->nvlinearsum, &N_VLinearSum_Serial);
  N_VDestroy(c);
}

TEST_F(SerialVectorOps, RejectsAVectorThatIsNotSerial) {
  EXPECT_THROW(UseCompiledSerialOps(nullptr), std::invalid_argument);
}

TEST_F(SerialVectorOps, LinearSumMatchesEveryCaseAndAlias) { CheckLinearSum(); }

// Lengths other than the truth state's take the loop that is not unrolled.
TEST_F(SerialVectorOps, LinearSumMatchesAtOtherLengths) {
  for (int n : {1, 5, 13}) {
    length_ = n;
    CheckLinearSum();
  }
}

void SerialVectorOps::CheckLinearSum() {
  const double coefficients[] = {1.0, -1.0, 0.0, 0.37, -0.37, 2.5e-3, 1.0 / 3.0};
  for (double a : coefficients) {
    for (double b : coefficients) {
      // alias: 0 none, 1 z = x, 2 z = y
      for (int alias = 0; alias < 3; ++alias) {
        N_Vector xp = Plain(), yp = Plain(), zp = Plain();
        N_Vector xc = Compiled(), yc = Compiled(), zc = Compiled();
        Fill(xp, xc);
        Fill(yp, yc);
        Fill(zp, zc);
        N_Vector outp = alias == 1 ? xp : alias == 2 ? yp : zp;
        N_Vector outc = alias == 1 ? xc : alias == 2 ? yc : zc;
        N_VLinearSum_Serial(a, xp, b, yp, outp);
        N_VLinearSum(a, xc, b, yc, outc);
        EXPECT_TRUE(Same(outp, outc)) << "a=" << a << " b=" << b << " alias=" << alias;
      }
    }
  }
}

TEST_F(SerialVectorOps, ElementwiseOpsMatch) {
  for (double c : {1.0, -1.0, 0.0, 0.731, -1e-7}) {
    for (bool in_place : {false, true}) {
      N_Vector xp = Plain(), zp = Plain(), xc = Compiled(), zc = Compiled();
      Fill(xp, xc);
      Fill(zp, zc);
      N_VScale_Serial(c, xp, in_place ? xp : zp);
      N_VScale(c, xc, in_place ? xc : zc);
      EXPECT_TRUE(Same(in_place ? xp : zp, in_place ? xc : zc)) << "scale c=" << c;
    }
    N_Vector xp = Plain(), zp = Plain(), xc = Compiled(), zc = Compiled();
    Fill(xp, xc);
    N_VAddConst_Serial(xp, c, zp);
    N_VAddConst(xc, c, zc);
    EXPECT_TRUE(Same(zp, zc)) << "addconst";
    N_VConst_Serial(c, zp);
    N_VConst(c, zc);
    EXPECT_TRUE(Same(zp, zc)) << "const";
    N_VCompare_Serial(std::fabs(c) * 1e-3, xp, zp);
    N_VCompare(std::fabs(c) * 1e-3, xc, zc);
    EXPECT_TRUE(Same(zp, zc)) << "compare";
  }
  N_Vector xp = Plain(), zp = Plain(), xc = Compiled(), zc = Compiled();
  Fill(xp, xc);
  N_VAbs_Serial(xp, zp);
  N_VAbs(xc, zc);
  EXPECT_TRUE(Same(zp, zc)) << "abs";
  N_VInv_Serial(xp, zp);
  N_VInv(xc, zc);
  EXPECT_TRUE(Same(zp, zc)) << "inv";
}

TEST_F(SerialVectorOps, NormsMatchToTheBit) {
  for (int trial = 0; trial < 60; ++trial) {
    length_ = trial % 3 == 0 ? 5 : kLength;
    N_Vector xp = Plain(), wp = Plain(), xc = Compiled(), wc = Compiled();
    Fill(xp, xc);
    Fill(wp, wc);
    EXPECT_TRUE(SameBits(N_VWrmsNorm_Serial(xp, wp), N_VWrmsNorm(xc, wc)));
    EXPECT_TRUE(SameBits(N_VWSqrSumLocal_Serial(xp, wp), N_VWSqrSumLocal(xc, wc)));
    EXPECT_TRUE(SameBits(N_VMaxNorm_Serial(xp), N_VMaxNorm(xc)));
    EXPECT_TRUE(SameBits(N_VMin_Serial(xp), N_VMin(xc)));
  }
  N_Vector zc = Compiled(), wc = Compiled();
  N_VConst(0.0, zc);
  N_VConst(1.0, wc);
  EXPECT_EQ(N_VWrmsNorm(zc, wc), 0.0);
}

TEST_F(SerialVectorOps, FusedOpsRunTheLibrarysFallbackSequence) {
  // What sundials_nvector.c does for a vector without fused operations: z = c0 X0, then
  // z += ci Xi through N_VLinearSum.
  double c[4] = {1.0, -0.25, 1.0 / 3.0, -1.0};
  for (int nvec = 1; nvec <= 4; ++nvec) {
    for (bool z_is_x0 : {false, true}) {
      N_Vector Xp[4], Xc[4];
      for (int i = 0; i < 4; ++i) {
        Xp[i] = Plain();
        Xc[i] = Compiled();
        Fill(Xp[i], Xc[i]);
      }
      N_Vector zp = z_is_x0 ? Xp[0] : Plain(), zc = z_is_x0 ? Xc[0] : Compiled();
      N_VScale_Serial(c[0], Xp[0], zp);
      for (int i = 1; i < nvec; ++i) N_VLinearSum_Serial(c[i], Xp[i], 1.0, zp, zp);
      ASSERT_EQ(N_VLinearCombination(nvec, c, Xc, zc), 0);
      EXPECT_TRUE(Same(zp, zc)) << "linear combination of " << nvec;
    }
  }
  N_Vector x_p = Plain(), x_c = Compiled();
  Fill(x_p, x_c);
  N_Vector Yp[3], Yc[3], Zp[3], Zc[3];
  for (int i = 0; i < 3; ++i) {
    Yp[i] = Plain();
    Yc[i] = Compiled();
    Fill(Yp[i], Yc[i]);
    Zp[i] = i == 1 ? Yp[i] : Plain();  // one output in place
    Zc[i] = i == 1 ? Yc[i] : Compiled();
  }
  for (int i = 0; i < 3; ++i) N_VLinearSum_Serial(c[i], x_p, 1.0, Yp[i], Zp[i]);
  ASSERT_EQ(N_VScaleAddMulti(3, c, x_c, Yc, Zc), 0);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(Same(Zp[i], Zc[i])) << "scale-add-multi " << i;
  for (int i = 0; i < 3; ++i) N_VScale_Serial(c[i], Yp[i], Yp[i]);
  ASSERT_EQ(N_VScaleVectorArray(3, c, Yc, Yc), 0);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(Same(Yp[i], Yc[i])) << "scale vector array " << i;
}

}  // namespace
}  // namespace tiltops::sim
