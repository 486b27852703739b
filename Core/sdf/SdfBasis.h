#pragma once
/// \file SdfBasis.h
/// Internal to the signed distance field: orthonormal Legendre polynomials on
/// [-1, 1], Gauss-Legendre rules, and the layout of total-degree polynomial
/// spaces in three (cells) and two (cell faces) variables.
///
/// A cell polynomial of degree p is sum c_ijk Pi(x) Pj(y) Pk(z) over
/// i + j + k <= p, where Pn = sqrt((2n + 1) / 2) * Legendre_n is orthonormal
/// on [-1, 1], so the tensor basis is orthonormal on the reference cube.
/// Coefficients are stored in "nested" order: for i, for j <= p - i, for
/// k <= p - i - j. Evaluation uses the three-term recurrence, O(p) per axis,
/// then one pass over the (p + 1)(p + 2)(p + 3) / 6 coefficients.

#include <array>
#include <cmath>
#include <vector>

namespace leaven::sdf {

/// Hard limit on the polynomial degree (SdfOptions::maximumDegree).
constexpr int kMaxDegree = 10;
/// Enough Gauss points per axis for any fit or projection used here.
constexpr int kMaxPoints = kMaxDegree + 2;
constexpr int kMaxCoefficients = (kMaxDegree + 1) * (kMaxDegree + 2) * (kMaxDegree + 3) / 6;

constexpr int coefficientCount(int p) {
  return (p + 1) * (p + 2) * (p + 3) / 6;
}

/// sqrt((2n + 1) / 2) for n = 0..12: the factors that make Legendre_n orthonormal.
inline constexpr double kLegendreScale[13] = {
    0.70710678118654757, 1.2247448713915889, 1.5811388300841898, 1.8708286933869707, 2.1213203435596424,
    2.3452078799117149,  2.5495097567963922, 2.7386127875258306, 2.9154759474226504, 3.082207001484488,
    3.2403703492039302,  3.3911649915626341, 3.5355339059327378};
static_assert(kMaxPoints < 13, "extend kLegendreScale");

/// sqrt((2n + 1) / 2): the factor that makes Legendre_n orthonormal.
inline double legendreScale(int n) {
  return kLegendreScale[n];
}

/// Orthonormal Legendre values P0..Pp at x, and optionally their derivatives.
inline void legendre(double x, int p, double* v, double* dv = nullptr) {
  double pm1 = 1.0, pn = x;     // Legendre_{n-1}, Legendre_n
  double dpm1 = 0.0, dpn = 1.0; // their derivatives
  v[0] = legendreScale(0);
  if (dv)
    dv[0] = 0.0;
  if (p == 0)
    return;
  v[1] = legendreScale(1) * x;
  if (dv)
    dv[1] = legendreScale(1);
  for (int n = 1; n < p; ++n) {
    const double next = ((2.0 * n + 1.0) * x * pn - n * pm1) / (n + 1.0);
    const double dnext = dpm1 + (2.0 * n + 1.0) * pn; // P'_{n+1} = P'_{n-1} + (2n + 1) P_n
    pm1 = pn;
    pn = next;
    dpm1 = dpn;
    dpn = dnext;
    v[n + 1] = legendreScale(n + 1) * pn;
    if (dv)
      dv[n + 1] = legendreScale(n + 1) * dpn;
  }
}

/// Legendre_n(x) and its derivative, unscaled (n >= 1, |x| < 1).
inline void legendreWithDerivative(int n, double x, double& pn, double& dpn) {
  double p0 = 1.0, p1 = x;
  for (int k = 1; k < n; ++k) {
    const double p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
    p0 = p1;
    p1 = p2;
  }
  pn = p1;
  dpn = n * (x * p1 - p0) / (x * x - 1.0);
}

/// Gauss-Legendre rules with 1..kMaxPoints points on [-1, 1], nodes ascending.
struct GaussRules {
  std::array<std::array<double, kMaxPoints>, kMaxPoints + 1> node{}, weight{};

  GaussRules() {
    const double pi = std::acos(-1.0);
    for (int n = 1; n <= kMaxPoints; ++n)
      for (int i = 0; i < n; ++i) {
        // Newton on Legendre_n from the usual cosine guess.
        double x = std::cos(pi * (i + 0.75) / (n + 0.5)), pn = 0.0, dpn = 1.0;
        for (int it = 0; it < 100; ++it) {
          legendreWithDerivative(n, x, pn, dpn);
          const double dx = pn / dpn;
          x -= dx;
          if (std::abs(dx) < 1e-16)
            break;
        }
        legendreWithDerivative(n, x, pn, dpn);
        node[n][n - 1 - i] = x;
        weight[n][n - 1 - i] = 2.0 / ((1.0 - x * x) * dpn * dpn);
      }
  }
};

inline const GaussRules& gauss() {
  static const GaussRules rules;
  return rules;
}

/// Evaluates the cell polynomial (nested order, degree p) and optionally its
/// gradient in reference coordinates xi in [-1, 1]^3.
inline double evaluate(const double* c, int p, double x, double y, double z, double* grad = nullptr) {
  double X[kMaxDegree + 1], Y[kMaxDegree + 1], Z[kMaxDegree + 1];
  double dX[kMaxDegree + 1], dY[kMaxDegree + 1], dZ[kMaxDegree + 1];
  if (!grad) {
    legendre(x, p, X);
    legendre(y, p, Y);
    legendre(z, p, Z);
    double v = 0.0;
    int m = 0;
    for (int i = 0; i <= p; ++i) {
      double vi = 0.0;
      for (int j = 0; j <= p - i; ++j) {
        double s = 0.0;
        for (int k = 0; k <= p - i - j; ++k)
          s += c[m++] * Z[k];
        vi += Y[j] * s;
      }
      v += X[i] * vi;
    }
    return v;
  }
  legendre(x, p, X, dX);
  legendre(y, p, Y, dY);
  legendre(z, p, Z, dZ);
  double v = 0.0, gx = 0.0, gy = 0.0, gz = 0.0;
  int m = 0;
  for (int i = 0; i <= p; ++i) {
    double vi = 0.0, vyi = 0.0, vzi = 0.0;
    for (int j = 0; j <= p - i; ++j) {
      double s = 0.0, ds = 0.0;
      for (int k = 0; k <= p - i - j; ++k) {
        s += c[m] * Z[k];
        ds += c[m] * dZ[k];
        ++m;
      }
      vi += Y[j] * s;
      vyi += dY[j] * s;
      vzi += Y[j] * ds;
    }
    v += X[i] * vi;
    gx += dX[i] * vi;
    gy += X[i] * vyi;
    gz += X[i] * vzi;
  }
  grad[0] = gx;
  grad[1] = gy;
  grad[2] = gz;
  return v;
}

/// Sum of squared coefficients per total degree 0..p (nested order).
inline void degreeNorms(const double* c, int p, double* normSquared) {
  for (int d = 0; d <= p; ++d)
    normSquared[d] = 0.0;
  int m = 0;
  for (int i = 0; i <= p; ++i)
    for (int j = 0; j <= p - i; ++j)
      for (int k = 0; k <= p - i - j; ++k, ++m)
        normSquared[i + j + k] += c[m] * c[m];
}

/// The coefficients of degree <= q (q <= p) of a degree-p polynomial, nested order.
inline std::vector<double> truncate(const std::vector<double>& c, int p, int q) {
  std::vector<double> out;
  out.reserve(coefficientCount(q));
  int m = 0;
  for (int i = 0; i <= p; ++i)
    for (int j = 0; j <= p - i; ++j)
      for (int k = 0; k <= p - i - j; ++k, ++m)
        if (i + j + k <= q)
          out.push_back(c[m]);
  return out;
}

} // namespace leaven::sdf
