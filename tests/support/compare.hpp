#pragma once
// Matrix comparison for tests: prints both operands on failure.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>

namespace coop::test {

template <typename A, typename B>
::testing::AssertionResult matrix_near(const char* a_expr, const char* b_expr, const char*,
                                       const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                                       double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << a_expr << " is " << a.rows() << "x" << a.cols()
                                         << " but " << b_expr << " is " << b.rows() << "x"
                                         << b.cols();
  }
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os.precision(17);
  os << "max |" << a_expr << " - " << b_expr << "| = " << err << " > " << tol << "\n"
     << a_expr << " =\n" << a << "\n" << b_expr << " =\n" << b;
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace coop::test

#define EXPECT_MATRIX_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::coop::test::matrix_near, a, b, tol)
#define ASSERT_MATRIX_NEAR(a, b, tol) ASSERT_PRED_FORMAT3(::coop::test::matrix_near, a, b, tol)
