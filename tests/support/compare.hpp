#pragma once
// Matrix comparison for tests: prints both operands on failure.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <iomanip>
#include <sstream>
#include <string>

namespace coop::test {

// A measured value for RecordProperty, in scientific notation (std::to_string prints 1e-9 as 0).
inline std::string sci(double v) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(3) << v;
  return os.str();
}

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
