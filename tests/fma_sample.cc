// A fused multiply-add on purpose (compiled with -mfma -ffp-contract=fast), for the test that
// tests/no_fma_check.sh finds one where there is one.
#include <cmath>

double fused(double a, double b, double c) { return std::fma(a, b, c); }

int main(int argc, char**) { return static_cast<int>(fused(argc, 2.0, 1.0)) == 3 ? 0 : 1; }
