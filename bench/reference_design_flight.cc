#include "bench/reference_design_flight.h"

#include <algorithm>
#include <cmath>

// Compiled twice (bench/CMakeLists.txt): into quadtune::reference with the project's flags and
// into quadtune::reference_native with -O3 -march=native.
#ifndef QUADTUNE_REFERENCE_NAMESPACE
#define QUADTUNE_REFERENCE_NAMESPACE reference
#endif

namespace quadtune::QUADTUNE_REFERENCE_NAMESPACE {

namespace {

// Vehicle (reference sheet).
constexpr double m = 0.027, l = 0.046, Ix = 16.571710e-6, Iy = 16.571710e-6, Iz = 29.261652e-6;
constexpr double Ip = 12.65625e-8, kF = 1.28192e-8, kM = 5.964552e-3, wmax = 2618.0, g = 9.81;

// Rest-to-rest quintic through the handout's waypoints; p, v, a per axis.
void reference(double t, double p[3], double v[3], double a[3]) {
  static const double times[6] = {0, 5, 20, 35, 50, 65};
  static const double points[6][3] = {{0, 0, 0}, {0, 0, 1}, {1, 0, 1},
                                      {1, 1, 1}, {0, 1, 1}, {0, 0, 1}};
  if (t >= 65.0) {
    for (int i = 0; i < 3; ++i) p[i] = points[5][i], v[i] = 0, a[i] = 0;
    return;
  }
  int k = 0;
  while (t >= times[k + 1]) ++k;
  const double T = times[k + 1] - times[k], s = (t - times[k]) / T;
  const double h = 10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s;
  const double dh = (30 * s * s - 60 * s * s * s + 30 * s * s * s * s) / T;
  const double ddh = (60 * s - 180 * s * s + 120 * s * s * s) / (T * T);
  for (int i = 0; i < 3; ++i) {
    const double d = points[k + 1][i] - points[k][i];
    p[i] = points[k][i] + h * d;
    v[i] = dh * d;
    a[i] = ddh * d;
  }
}

double sat(double s, double b) { return std::max(-1.0, std::min(1.0, s / b)); }

// dX/dt of eqs (1)-(6) for U and Omega.
void derivative(const double x[12], const double u[4], double omega, double dx[12]) {
  const double cph = std::cos(x[3]), sph = std::sin(x[3]), cth = std::cos(x[4]),
               sth = std::sin(x[4]), cps = std::cos(x[5]), sps = std::sin(x[5]);
  for (int i = 0; i < 6; ++i) dx[i] = x[i + 6];
  dx[6] = (cph * sth * cps + sph * sps) * u[0] / m;
  dx[7] = (cph * sth * sps - sph * cps) * u[0] / m;
  dx[8] = cph * cth * u[0] / m - g;
  dx[9] = x[10] * x[11] * (Iy - Iz) / Ix - Ip / Ix * omega * x[10] + u[1] / Ix;
  dx[10] = x[9] * x[11] * (Iz - Ix) / Iy + Ip / Iy * omega * x[9] + u[2] / Iy;
  dx[11] = x[9] * x[10] * (Ix - Iy) / Iz + u[3] / Iz;
}

}  // namespace

reference::FlightSummary fly_design(double kd, double hold_s) {
  const double kp = 40, k[4] = {15, 100, 100, 10}, lam[4] = {7, 15, 15, 5}, b[4] = {1, 1, 1, 1};
  const double a = l / std::sqrt(2.0);
  double x[12] = {0};
  double omega_prev = 0;
  const long steps = std::lround((65.0 + hold_s) * 1000.0);
  double sum_sq = 0, max_err = 0;
  for (long n = 0; n < steps; ++n) {
    double p[3], v[3], acc[3];
    reference(n * 1e-3, p, v, acc);
    const double ex = x[0] - p[0], ey = x[1] - p[1], ez = x[2] - p[2];
    const double err = std::sqrt(ex * ex + ey * ey + ez * ez);
    sum_sq += err * err;
    max_err = std::max(max_err, err);
    if (err > 2.0 || std::cos(x[3]) * std::cos(x[4]) < std::cos(80.0 * M_PI / 180.0)) {
      return {std::sqrt(sum_sq / (n + 1)), max_err, n};
    }
    // Controller (seed eqs (10)-(13), outer PD loop).
    const double s1 = (x[8] - v[2]) + lam[0] * ez;
    const double u1 = m / (std::cos(x[3]) * std::cos(x[4])) *
                      (g + acc[2] - lam[0] * (x[8] - v[2]) - k[0] * sat(s1, b[0]));
    const double fx = m * (-kp * ex - kd * (x[6] - v[0]) + acc[0]);
    const double fy = m * (-kp * ey - kd * (x[7] - v[1]) + acc[1]);
    const double theta_d = std::asin(std::max(-1.0, std::min(1.0, fx / u1)));
    const double phi_d = std::asin(std::max(-1.0, std::min(1.0, -fy / u1)));
    const double s2 = x[9] + lam[1] * (x[3] - phi_d);
    const double s3 = x[10] + lam[2] * (x[4] - theta_d);
    const double s4 = x[11] + lam[3] * x[5];
    const double u2 = -x[10] * x[11] * (Iy - Iz) + Ip * omega_prev * x[10] - Ix * lam[1] * x[9] -
                      Ix * k[1] * sat(s2, b[1]);
    const double u3 = -x[9] * x[11] * (Iz - Ix) - Ip * omega_prev * x[9] - Iy * lam[2] * x[10] -
                      Iy * k[2] * sat(s3, b[2]);
    const double u4 = -x[9] * x[10] * (Ix - Iy) - Iz * lam[3] * x[11] - Iz * k[3] * sat(s4, b[3]);
    // Allocation (inverse mixer), clamp, then the wrench the rotors really give.
    const double q[4] = {
        u1 / (4 * kF) - u2 / (4 * kF * a) - u3 / (4 * kF * a) - u4 / (4 * kM * kF),
        u1 / (4 * kF) - u2 / (4 * kF * a) + u3 / (4 * kF * a) + u4 / (4 * kM * kF),
        u1 / (4 * kF) + u2 / (4 * kF * a) + u3 / (4 * kF * a) - u4 / (4 * kM * kF),
        u1 / (4 * kF) + u2 / (4 * kF * a) - u3 / (4 * kF * a) + u4 / (4 * kM * kF)};
    double w[4], w2[4];
    for (int i = 0; i < 4; ++i) {
      w[i] = std::min(std::sqrt(std::max(q[i], 0.0)), wmax);
      w2[i] = w[i] * w[i];
    }
    const double u[4] = {
        kF * (w2[0] + w2[1] + w2[2] + w2[3]), kF * a * (-w2[0] - w2[1] + w2[2] + w2[3]),
        kF * a * (-w2[0] + w2[1] + w2[2] - w2[3]), kF * kM * (-w2[0] + w2[1] - w2[2] + w2[3])};
    const double omega = w[0] - w[1] + w[2] - w[3];
    omega_prev = omega;
    // RK4, 1 ms.
    const double h = 1e-3;
    double k1[12], k2[12], k3[12], k4[12], tmp[12];
    derivative(x, u, omega, k1);
    for (int i = 0; i < 12; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    derivative(tmp, u, omega, k2);
    for (int i = 0; i < 12; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    derivative(tmp, u, omega, k3);
    for (int i = 0; i < 12; ++i) tmp[i] = x[i] + h * k3[i];
    derivative(tmp, u, omega, k4);
    for (int i = 0; i < 12; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return {std::sqrt(sum_sq / steps), max_err, steps};
}

}  // namespace quadtune::QUADTUNE_REFERENCE_NAMESPACE
